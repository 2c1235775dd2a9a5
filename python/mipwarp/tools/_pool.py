"""mipwarp-batch's local process pool: one job list at a time per worker, so
that the run knows which jobs a worker held when it died.

concurrent.futures' ProcessPoolExecutor cannot say that: when one worker dies
every pending future fails with BrokenProcessPool and the pool is unusable. Here
each worker has a pipe of its own; the main process hands it one Group, reads
one JobResult per job as it ends, and watches its process sentinel. A worker
that dies (the OOM killer, a SIGKILL, a crash in a decoder) costs only the jobs
it had not finished: they go once more to a fresh worker, then are reported
failed. A worker silent for longer than `timeout` seconds in a job (a job that
hangs), or STARTUP_TIMEOUT seconds before it is ready, is killed and counts as
one that died.
"""

from __future__ import annotations

import collections
import multiprocessing
import multiprocessing.connection
import signal
import time
from typing import Callable, Iterator

from ._jobs import Group, JobResult, Options

#: Seconds a worker told to stop may take to exit before it is killed: it only
#: has to return from reading its pipe.
SHUTDOWN_TIMEOUT = 5.0

#: Seconds a spawned worker may take to be ready (to import numpy, cv2, OpenImageIO and mipwarp: 1 to 3 s
#: on a loaded 2-core machine) before it counts as lost; not part of a job's --timeout.
STARTUP_TIMEOUT = 120.0

#: Tries of a job list whose worker died: the first, and one on a fresh worker.
ATTEMPTS = 2

_STOP_SIGNALS = {signal.SIGINT, signal.SIGTERM}

#: A worker's first message: its imports are done, the job's clock starts.
_READY = "ready"


def _serve(conn, run: Callable) -> None:
    """A worker: runs the Groups it is sent, one JobResult at a time, until None or the pipe closes.
    Ctrl-C and SIGTERM are the main process's to handle: it stops the workers itself."""
    for s in _STOP_SIGNALS:
        signal.signal(s, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOP_SIGNALS)
    conn.send(_READY)
    while True:
        try:
            task = conn.recv()
        except EOFError:  # the main process is gone
            return
        if task is None:
            return
        group, options = task
        for result in run(group, options):
            conn.send(result)


def _describe(exitcode: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            return f"killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"killed by signal {-exitcode}"
    return f"exit code {exitcode}"


class _Worker:
    def __init__(self, context, run: Callable):
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_serve, args=(child, run), daemon=True)
        # Blocked while it starts, so the worker never sees a Ctrl-C to the
        # terminal's process group (its interpreter would print a traceback
        # before _serve ignores it); pending ones reach the main process after.
        old = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
        try:
            self.process.start()
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
        child.close()
        self.group: Group | None = None
        self.done = 0           # results received for self.group
        self.attempt = 0        # of self.group
        self.ready = False      # it has sent _READY
        self.heard = time.monotonic()

    def kill(self) -> None:
        if self.process.is_alive():
            self.process.kill()
        self.process.join(SHUTDOWN_TIMEOUT)
        self.conn.close()


class LocalPool:
    """Runs Groups on `size` spawned worker processes (spawned, not forked: a
    fork of a process whose OpenCV or OpenImageIO threads hold a lock would
    deadlock). Use it in a with block: leaving it, normally or by an
    exception (a stop signal), kills the workers still running."""

    def __init__(self, run: Callable[[Group, Options], Iterator[JobResult]], size: int, timeout: float | None):
        self.run, self.size, self.timeout = run, size, timeout
        self.context = multiprocessing.get_context("spawn")
        self.workers: list[_Worker] = []

    def __enter__(self) -> LocalPool:
        return self

    def __exit__(self, *exc) -> None:
        for w in self.workers:
            if w.group is None and w.process.is_alive():
                try:
                    w.conn.send(None)
                except OSError:
                    pass
        deadline = time.monotonic() + SHUTDOWN_TIMEOUT
        for w in self.workers:
            if w.group is None:
                w.process.join(max(0.0, deadline - time.monotonic()))
            w.kill()  # a busy worker is abandoned: its temporary is removed by the caller's sweep
        self.workers = []

    def abandoned(self) -> int:
        """The jobs the workers were running (not yet finished) when the run stopped."""
        return sum(len(w.group.jobs) - w.done for w in self.workers if w.group is not None)

    def results(self, options: Options, groups: list[Group]) -> Iterator[JobResult]:
        """The result of every job of `groups`, as each ends; a job whose
        worker died twice, or went silent for `timeout` seconds twice, ends
        with an error saying so."""
        queue = collections.deque((g, 1) for g in groups)
        while queue or any(w.group for w in self.workers):
            self.workers = [w for w in self.workers if w.group is not None or w.process.is_alive()]
            for w in self.workers:
                if w.group is None and queue:
                    self._hand(w, options, *queue.popleft())
            while queue and len(self.workers) < self.size:
                w = _Worker(self.context, self.run)
                self.workers.append(w)
                self._hand(w, options, *queue.popleft())
            busy = [w for w in self.workers if w.group is not None]
            limits = [w.heard + self._limit(w) for w in busy if self._limit(w) is not None]
            wait = max(0.0, min(limits) - time.monotonic()) if limits else None
            ready = multiprocessing.connection.wait([w.conn for w in busy] + [w.process.sentinel for w in busy],
                                                    timeout=wait)
            for w in busy:
                lost = None
                if w.conn in ready:
                    try:
                        result = w.conn.recv()
                    except (EOFError, OSError):  # died: its sentinel says how
                        w.process.join(SHUTDOWN_TIMEOUT)
                        lost = _describe(w.process.exitcode)
                    else:
                        w.heard = time.monotonic()
                        if result == _READY:
                            w.ready = True
                            continue
                        w.done += 1
                        if w.done == len(w.group.jobs):
                            w.group = None
                        yield result
                        continue
                elif w.process.sentinel in ready:
                    w.process.join(SHUTDOWN_TIMEOUT)
                    lost = _describe(w.process.exitcode)
                elif self._limit(w) is not None and time.monotonic() - w.heard >= self._limit(w):
                    lost = (f"silent for {self.timeout:g} s (--timeout), so killed" if w.ready else
                            f"not ready after {STARTUP_TIMEOUT:g} s, so killed")
                if lost is None:
                    continue
                group, attempt = Group(w.group.input, w.group.jobs[w.done:]), w.attempt
                w.kill()
                self.workers.remove(w)
                if attempt < ATTEMPTS:
                    queue.appendleft((group, attempt + 1))  # on a fresh worker, before the rest
                else:
                    for job in group.jobs:
                        yield JobResult(group.input, job.output, f"{group.input}: its worker was lost on each of "
                                                           f"{ATTEMPTS} tries (the last {lost})", 0.0)

    def _limit(self, w: _Worker) -> float | None:
        """Seconds `w` may stay silent: starting, or in a job."""
        return self.timeout if w.ready else STARTUP_TIMEOUT

    def _hand(self, w: _Worker, options: Options, group: Group, attempt: int) -> None:
        w.group, w.done, w.attempt, w.heard = group, 0, attempt, time.monotonic()
        try:
            w.conn.send((group, options))
        except OSError:  # it died idle: its sentinel reports it at the next wait, and the group goes on
            pass
