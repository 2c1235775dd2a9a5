"""The GIL is released during a warp: Python threads run warps at once (on
one shared Mipmap too) and get the results of a single thread."""

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import cv2
import numpy as np

import mipwarp
from conftest import random_image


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


def test_gil_is_released():
    # A Python thread counting while another warps: with the GIL held by the
    # warp it would stall for the warp's whole duration.
    src = random_image((1000, 1400, 3), np.uint8)
    ticks, done = 0, threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1

    counter = threading.Thread(target=count)
    before = mipwarp.getNumThreads()
    mipwarp.setNumThreads(1)  # one core for the warp, one for the counter
    counter.start()
    try:
        start, t0 = time.perf_counter(), ticks
        time.sleep(0.1)
        rate = (ticks - t0) / (time.perf_counter() - start)  # the counter running alone
        start, t0 = time.perf_counter(), ticks
        mipwarp.warpPerspective(src, np.diag([0.7, 0.7, 1.0]), (980, 700), filter=mipwarp.FILTER_EWA)
        elapsed, counted = time.perf_counter() - start, ticks - t0
    finally:
        done.set()
        counter.join()
        mipwarp.setNumThreads(before)
    assert elapsed > 0.05, "the warp is too short to tell"
    assert counted > 0.1 * rate * elapsed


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
