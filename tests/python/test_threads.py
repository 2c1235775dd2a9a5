"""The GIL is released during a warp (shown by an ordering of events, not by
timing: bench/bench_gil.py measures how much Python runs meanwhile); Python
threads run warps at once (on one shared Mipmap too) and get the results of a
single thread."""

import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import cv2
import numpy as np

import mipwarp
from helpers import random_image


def homographies(n):
    rng = np.random.default_rng(3)
    for _ in range(n):
        H = np.array([[0.5, 0.0, 4.0], [0.0, 0.5, 3.0], [0.0, 0.0, 1.0]])
        H[:2] += rng.normal(0.0, 0.05, (2, 3))
        H[2, :2] = rng.normal(0.0, 0.0005, 2)
        yield H


def test_threads_on_a_shared_mipmap_and_on_arrays():
    src = random_image((300, 400, 3), np.uint8)
    pyramid = mipwarp.Mipmap(src)
    Hs = list(homographies(16))
    expected = [mipwarp.warpPerspective(pyramid, H, (200, 150)) for H in Hs]
    with ThreadPoolExecutor(max_workers=4) as pool:
        shared = list(pool.map(lambda H: mipwarp.warpPerspective(pyramid, H, (200, 150)), Hs))
        separate = list(pool.map(lambda H: mipwarp.warpPerspective(src, H, (200, 150)), Hs))
    for e, a, b in zip(expected, shared, separate):
        np.testing.assert_array_equal(a, e)
        np.testing.assert_array_equal(b, e)


def test_gil_is_released_during_a_warp():
    # With a switch interval longer than the test, a thread gives the GIL up
    # only where it releases it itself: the main thread then runs Python code
    # while the worker is between "warping" and "returned" only if the warp
    # released the GIL. The worker warps until the main thread has seen that,
    # at most ATTEMPTS times, so a slow machine only takes longer.
    src = random_image((200, 300, 3), np.uint8)
    attempts, phase, seen = 100, ["started"], threading.Event()

    def worker():
        for _ in range(attempts):
            if seen.is_set():
                break
            phase[0] = "warping"
            mipwarp.warpPerspective(src, np.diag([0.7, 0.7, 1.0]), (210, 140), filter=mipwarp.FILTER_EWA)
            phase[0] = "returned"
        phase[0] = "done"

    interval = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        thread = threading.Thread(target=worker)
        thread.start()
        while phase[0] != "done" and not seen.is_set():
            if phase[0] == "warping":
                seen.set()
            time.sleep(0)  # gives the GIL up, and takes it back only when the worker lets go of it
        thread.join()
    finally:
        sys.setswitchinterval(interval)
    assert seen.is_set(), f"no Python code ran during any of {attempts} warps: the warp holds the GIL"


def test_thread_count_is_mipwarps_own_and_does_not_change_results():
    src = random_image((200, 260, 3), np.float32)
    H = np.array([[0.4, 0.1, 3.0], [0.05, 0.45, 2.0], [0.0005, 0.0003, 1.0]])
    before, cv2_before = mipwarp.getNumThreads(), cv2.getNumThreads()
    try:
        results = []
        for n in (0, 1, 2, 3):
            mipwarp.setNumThreads(n)
            if n > 0:
                assert mipwarp.getNumThreads() == n
            assert cv2.getNumThreads() == cv2_before
            results.append(mipwarp.warpPerspective(src, H, (120, 100)))
        for r in results[1:]:
            np.testing.assert_array_equal(r, results[0])
    finally:
        mipwarp.setNumThreads(before)
    assert mipwarp.getNumThreads() == before
