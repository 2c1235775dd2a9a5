"""mipwarp-batch on a Dask distributed cluster: connecting (with the checks
that the workers can run the jobs) and running the jobs there.

Every wait is bounded. Connecting, the first worker and the workers' import
check each take at most CONNECT_TIMEOUT seconds: a scheduler that does not
answer, or a worker that accepts a call and never replies, ends the run with
one line. While jobs run, a run in which no job list ends for `timeout`
seconds (all workers gone, or all stuck) fails the lists still pending,
naming them, and ends.

Retries are Dask's own: a task that raises (an unexpected error on a worker,
or a worker that joined late without mipwarp) is tried once more
(`retries=1`); a task whose worker dies is rescheduled by the scheduler up to
its `distributed.scheduler.allowed-failures` times (default 3; set it to 1
for the local pool's rule of one retry) and then fails with KilledWorker. Either
way the job is reported failed, with the input named.
"""

from __future__ import annotations

import sys
import time
from typing import Iterator

from . import need
from ._io import ToolError
from ._jobs import Group, JobResult, Options, run_group

#: Seconds to wait for the Dask scheduler to answer, for a first worker, and for the workers' import check.
CONNECT_TIMEOUT = 10

#: Seconds between looks at the run's futures when none has finished: how soon the timeout is noticed
#: (a stop signal interrupts the wait at once).
POLL = 0.2


def connect(address: str, quiet: bool):
    """A Client of the Dask scheduler at `address` whose workers can run the
    jobs, or a ToolError within about 3 * CONNECT_TIMEOUT seconds."""
    Client = need("distributed").Client

    if not quiet:
        print(f"mipwarp-batch: connecting to the Dask scheduler at {address} ...", file=sys.stderr, flush=True)
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as e:
        raise ToolError(f"cannot connect to the Dask scheduler at {address}: {e}") from None
    try:
        try:
            client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
        except TimeoutError:
            raise ToolError(f"the Dask scheduler at {address} has no workers (waited {CONNECT_TIMEOUT} s)") from None

        def missing():  # runs on each worker: a nested function travels by value, not by its module's name
            try:
                import mipwarp.tools.batch  # noqa: F401
            except ImportError as e:  # the package that is missing, not the module that needed it
                return e.name.partition(".")[0] if e.name else str(e)
            except SystemExit as e:  # need()'s MissingDependency, by a builtin name: nothing of mipwarp's travels
                return getattr(e, "package", str(e))
            return None

        try:
            answers = client.run(missing, callback_timeout=CONNECT_TIMEOUT)
        except TimeoutError:
            raise ToolError(f"the Dask workers of the scheduler at {address} did not answer within "
                            f"{CONNECT_TIMEOUT} s") from None
        lacking = {worker: name for worker, name in answers.items() if name}
        if lacking:
            workers = sorted(lacking)
            where = (f"the Dask worker {workers[0]}" if len(workers) == 1 else
                     f"{len(workers)} Dask workers ({', '.join(workers)})")
            raise ToolError(f"{where} of the scheduler at {address} cannot import "
                            f"{', '.join(sorted(set(lacking.values())))}: install mipwarp (with OpenImageIO) there")
    except BaseException:
        client.close()
        raise
    return client


class DaskRun:
    """Runs Groups as Dask tasks. Use it in a with block: leaving it by an
    exception (a stop signal) cancels the tasks not finished: queued ones do
    not start; running ones finish on their workers (Dask cannot stop a
    running task), their outputs complete or absent, never partial."""

    def __init__(self, client, timeout: float | None):
        self.client, self.timeout = client, timeout
        self.pending: dict = {}  # future: its Group

    def __enter__(self) -> DaskRun:
        return self

    def __exit__(self, *exc) -> None:
        if self.pending:  # one message to the scheduler, which answered all along
            self.client.cancel(list(self.pending))

    def abandoned(self) -> None:
        """Unknown here: which tasks the workers were running is the scheduler's to say."""
        return None

    def results(self, options: Options, groups: list[Group]) -> Iterator[JobResult]:
        from distributed import as_completed

        self.pending = {self.client.submit(run_group, g, options, pure=False, retries=1): g for g in groups}
        # Results gathered in Dask's event loop as tasks end, not one round trip
        # per result from here: a client slower than its workers leaves results
        # on them, which a lost worker takes along (and Dask computes again).
        finished = as_completed(list(self.pending), with_results=True, raise_errors=False)
        last = time.monotonic()
        while self.pending:
            if not finished.has_ready():
                if self.timeout is not None and time.monotonic() - last >= self.timeout:
                    yield from self._give_up()
                    return
                time.sleep(POLL)  # a stop signal interrupts it
                continue
            for future, result in finished.next_batch(block=False):
                group = self.pending.pop(future)
                last = time.monotonic()
                # By the value, not future.status: a result gathered before its
                # worker died is whole, though the scheduler then marks the key lost.
                if isinstance(result, list):
                    yield from result
                    continue
                # KilledWorker, or what the task raised on each try: (type, exception, traceback)
                e = result[1] if isinstance(result, tuple) else result
                why = f"{type(e).__name__}: {' '.join(str(e).split())}"
                for job in group.jobs:
                    yield JobResult(group.input, job.output, f"{group.input}: on the Dask cluster: {why}", 0.0)

    def _give_up(self) -> Iterator[JobResult]:
        """Fails and cancels the pending jobs of a run in which none ended for `timeout` seconds."""
        stuck, self.pending = self.pending, {}
        self.client.cancel(list(stuck))
        for group in stuck.values():
            for job in group.jobs:
                yield JobResult(group.input, job.output, f"{group.input}: no job ended on the Dask cluster for "
                                f"{self.timeout:g} s (--timeout): cancelled", 0.0)
