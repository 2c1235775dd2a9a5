"""A fault of the tests in test_tools_faults.py, loaded by every Python process
started with this folder on PYTHONPATH (the batch tool's workers, local or
Dask): the worker about to rename the temporary of the output named by
MIPWARP_TEST_HOLD (its pixels written, not yet flushed) creates the file
held.PID in the folder MIPWARP_TEST_EVENTS and waits there, holding the job,
until the file `release` exists in that folder. A test kills it (a worker lost
while it holds a job, its temporary on disk) or changes the disk under it,
then releases it.
"""

import os

_hold = os.environ.get("MIPWARP_TEST_HOLD")

if _hold:
    import time

    from mipwarp.tools import _io

    _events = os.environ["MIPWARP_TEST_EVENTS"]
    _flush = _io._flush_to_disk
    _temporary = os.path.join(os.path.dirname(_hold), "." + os.path.splitext(os.path.basename(_hold))[0] + ".part")

    def _held_flush(path):
        if path.startswith(_temporary):
            with open(os.path.join(_events, f"held.{os.getpid()}"), "w"):
                pass
            while not os.path.exists(os.path.join(_events, "release")):  # a test's event, seen within 10 ms
                time.sleep(0.01)
        _flush(path)

    _io._flush_to_disk = _held_flush
