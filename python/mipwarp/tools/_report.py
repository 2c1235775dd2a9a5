"""What mipwarp-batch says of a run: a progress bar, the record of every job
(--log run.jsonl), and the closing lines: the counts, each failure, and the
failed inputs on one line."""

from __future__ import annotations

import json
import os
import sys

from . import need
from ._common import say
from ._jobs import JobResult

tqdm = need("tqdm").tqdm


class Report:
    """Counts the jobs as they end. `log`: a file receiving one JSON object
    per job ({"input", "output", "status", "error", "seconds"}, status one of
    written, failed, skipped, cancelled), each line flushed as it is written
    so that a killed run leaves the record of what it did; `append` (--resume)
    adds to the record of the run it finishes instead of replacing it."""

    def __init__(self, jobs: list[tuple[str, str]], sources: int, log: str | None, quiet: bool, append: bool = False):
        self.jobs, self.sources = jobs, sources  # every (input, output) of the job list, in order
        self.existed = {output for _, output in jobs if os.path.lexists(output)}
        self.failures: list[JobResult] = []
        self.ended: set[str] = set()
        self.written = self.skipped = 0
        self.appeared = 0  # outputs of a stopped run written by a worker whose result did not arrive
        self.log = open(log, "a" if append else "w") if log else None
        self.bar = tqdm(total=len(jobs), unit="image", disable=quiet, file=sys.stderr)

    def _record(self, input: str, output: str, status: str, error: str | None = None, seconds: float = 0.0):
        if self.log:
            self.log.write(json.dumps({"input": input, "output": output, "status": status, "error": error,
                                       "seconds": round(seconds, 4)}) + "\n")
            self.log.flush()

    def skip(self, input: str, output: str) -> None:
        """A job of --resume whose output exists."""
        self.skipped += 1
        self.ended.add(output)
        self._record(input, output, "skipped")
        self.bar.update(1)

    def add(self, r: JobResult) -> None:
        self.ended.add(r.output)
        if r.error:
            self.failures.append(r)
        else:
            self.written += 1
        self._record(r.input, r.output, "failed" if r.error else "written", r.error, r.seconds)
        self.bar.update(1)

    def close(self) -> None:
        """Records the jobs that never ended (a stopped run) as cancelled, but
        for those whose output appeared: written, its result not yet received."""
        self.bar.close()
        for input, output in self.jobs:
            if output not in self.ended:
                if output not in self.existed and os.path.lexists(output):
                    self.appeared += 1
                    self.written += 1
                    self.ended.add(output)
                    self._record(input, output, "written")
                else:
                    self._record(input, output, "cancelled")
        if self.log:
            self.log.close()

    def not_run(self) -> int:
        return len(self.jobs) - len(self.ended)

    def finish(self, resume: bool) -> int:
        """The closing lines of a run that ended; its exit code."""
        for r in self.failures:
            print(f"mipwarp-batch: failed: {r.output}: {r.error}", file=sys.stderr)
        skipped = f", {self.skipped} skipped (their outputs exist)" if resume else ""
        say(f"{self.written} written, {len(self.failures)} failed{skipped}, from {self.sources} sources")
        if not self.failures:
            return 0
        inputs = list(dict.fromkeys(r.input for r in self.failures))
        print(f"mipwarp-batch: {len(self.failures)} jobs failed, of the inputs {', '.join(inputs)}; once they are "
              "fixed, the same command with --resume runs them alone", file=sys.stderr)
        return 1

    def stopped(self, signal_name: str, abandoned: int | None) -> None:
        """The one line of a run stopped by a signal."""
        running = (f"{abandoned - self.appeared} abandoned while running, the rest cancelled" if abandoned is not None else
                   "cancelled, or abandoned while running")
        print(f"mipwarp-batch: stopped by {signal_name}: {self.written} written, {len(self.failures)} failed, "
              f"{self.not_run()} not run ({running}); the same command with --resume finishes the rest",
              file=sys.stderr, flush=True)
