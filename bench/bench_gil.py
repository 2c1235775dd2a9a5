"""How much Python code runs in another thread while a warp runs: a counter
thread's rate during a warp over its rate alone (1.0: the warp costs the
Python thread nothing; near 0: the warp holds the GIL). The warp runs on one
of mipwarp's threads, so that on two cores the counter has a core of its own.
Prints one JSON object per line; tests/python/test_threads.py only checks that
the GIL is released at all.

    python3 bench/bench_gil.py [--reps 5]
"""

import argparse
import json
import statistics
import threading
import time

import numpy as np

import mipwarp


def counter_ratio(src, M, dsize):
    """The counter's rate during one warp over its rate in the 0.1 s before it, and the warp's seconds."""
    ticks, done = [0], threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        start, t0 = time.perf_counter(), ticks[0]
        time.sleep(0.1)
        alone = (ticks[0] - t0) / (time.perf_counter() - start)
        start, t0 = time.perf_counter(), ticks[0]
        mipwarp.warpPerspective(src, M, dsize, filter=mipwarp.FILTER_EWA)
        elapsed, counted = time.perf_counter() - start, ticks[0] - t0
    finally:
        done.set()
        counter.join()
    return counted / elapsed / alone, elapsed


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5)
    args = ap.parse_args()
    src = (np.random.default_rng(0).random((1000, 1400, 3)) * 255).astype(np.uint8)
    before = mipwarp.getNumThreads()
    mipwarp.setNumThreads(1)
    try:
        runs = [counter_ratio(src, np.diag([0.7, 0.7, 1.0]), (980, 700)) for _ in range(args.reps)]
    finally:
        mipwarp.setNumThreads(before)
    print(json.dumps({"kind": "python_gil", "filter": "ewa", "src": "1400x1000 8UC3", "dsize": "980x700",
                      "median_ratio": statistics.median(r for r, _ in runs),
                      "median_warp_ms": 1e3 * statistics.median(t for _, t in runs), "reps": args.reps}))


if __name__ == "__main__":
    main()
