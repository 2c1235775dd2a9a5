"""The Python calls run the core's WarpPlan: cv2 warps what the plan gives
OpenCV (the whole call, or the region of magnified pixels and the hand-over
band) with the GIL held, then the filter runs without it, nothing called back
into Python. Only cv2.error makes mipwarp warp a call itself; every other
error from cv2 reaches the caller. A new array is 0 wherever the warp leaves
its pixels, on cv2's path too."""

from concurrent.futures import ThreadPoolExecutor

import cv2
import numpy as np
import pytest

import mipwarp
from helpers import random_image

_mipwarp = mipwarp._mipwarp


def ground_plane():
    """96x96 source, 80x60 destination: footprints from 7.4 texels down to
    0.13, a third of them minified (the partly magnified call's path)."""
    src_quad = np.float32([[0, 0], [95, 0], [60, 95], [35, 95]])
    dst_quad = np.float32([[0, 0], [79, 0], [79, 59], [0, 59]])
    return cv2.getPerspectiveTransform(dst_quad, src_quad), (80, 60)


SHIFT = np.float64([[1, 0, 20], [0, 1, 0]])  # the left 20 columns map outside the source


def primed_heap(shape, dtype):
    """Frees a few arrays of 0xAB of the destination's size, so that memory
    handed out without clearing shows them."""
    for _ in range(4):
        junk = np.full(shape, 0xAB, dtype)
        del junk
    for _ in range(4):
        cv2.warpAffine(np.full(shape, 0xAB, dtype), np.float64([[1, 0, 0], [0, 1, 0]]), shape[1::-1])


@pytest.mark.parametrize("flags", [cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_CUBIC])
@pytest.mark.parametrize("function", ["warpAffine", "warpPerspective"])
def test_new_array_is_zero_where_border_transparent_leaves_it(flags, function):
    # INTER_NEAREST is cv2's own call, which allocates without clearing: the
    # pixels it leaves held the heap's old contents (those of freed arrays).
    src = random_image((30, 40, 3), np.uint8, seed=2)
    M = SHIFT if function == "warpAffine" else np.vstack([SHIFT, [0, 0, 1]])
    for _ in range(8):
        primed_heap(src.shape, src.dtype)
        out = getattr(mipwarp, function)(src, M, (40, 30), flags=flags, borderMode=cv2.BORDER_TRANSPARENT)
        assert not out[:, :19].any()
        assert np.array_equal(out[:, 20:], src[:, :20])


class Raises:
    """A stand-in for cv2's warps that raises `error` and counts its calls."""

    def __init__(self, error):
        self.error, self.calls = error, 0

    def __call__(self, *args):
        self.calls += 1
        raise self.error


TURN = cv2.getRotationMatrix2D((23.5, 19.5), 33, 1.0)


@pytest.mark.parametrize("error", [MemoryError(), KeyboardInterrupt(), RuntimeError("not cv2's")])
def test_errors_other_than_cv2s_propagate(monkeypatch, error):
    # A whole call (a turn at 1:1) and a partly magnified one (the region).
    src = random_image((40, 48), np.uint8, seed=1)
    to_source, dsize = ground_plane()
    plane = random_image((96, 96), np.uint8, seed=3)
    for function, call in [
        ("warpAffine", lambda: mipwarp.warpAffine(src, TURN, (48, 40))),
        ("warpPerspective", lambda: mipwarp.warpPerspective(plane, to_source, dsize, flags=cv2.WARP_INVERSE_MAP)),
    ]:
        stand_in = Raises(error)
        monkeypatch.setattr(_mipwarp._cv2, function, stand_in)
        with pytest.raises(type(error)):
            call()
        assert stand_in.calls == 1


def test_cv2_error_makes_mipwarp_warp_itself(monkeypatch):
    # Where cv2 declines a call, the result is the library's own OpenCV warp,
    # which agrees with cv2 within its 1/32-texel grid.
    src = np.add.outer(np.arange(40.0), np.arange(48.0)).astype(np.uint8)
    expected = cv2.warpAffine(src, TURN, (48, 40))
    stand_in = Raises(cv2.error("declined"))
    monkeypatch.setattr(_mipwarp._cv2, "warpAffine", stand_in)
    out = mipwarp.warpAffine(src, TURN, (48, 40))
    assert stand_in.calls == 1
    assert np.abs(out.astype(int) - expected).max() <= 1


def test_region_is_cv2s_warp_of_the_plans_region(monkeypatch):
    # The stand-in records the region's call: cv2's own warp of a rectangle,
    # its matrix shifted to the rectangle's origin, WARP_INVERSE_MAP set.
    to_source, dsize = ground_plane()
    src = random_image((96, 96), np.uint8, seed=3)
    expected = mipwarp.warpPerspective(src, to_source, dsize, flags=cv2.WARP_INVERSE_MAP)
    calls = []

    def recording(image, M, size, dst, flags, border, value):
        calls.append((M.copy(), size, flags))
        return cv2.warpPerspective(image, M, size, dst, flags, border, value)

    monkeypatch.setattr(_mipwarp._cv2, "warpPerspective", recording)
    out = mipwarp.warpPerspective(src, to_source, dsize, flags=cv2.WARP_INVERSE_MAP)
    assert np.array_equal(out, expected)
    assert len(calls) == 1
    M, size, flags = calls[0]
    assert flags & cv2.WARP_INVERSE_MAP and size[0] <= dsize[0] and size[1] <= dsize[1]


def partly_magnified(seed):
    to_source, dsize = ground_plane()
    src = random_image((96, 96, 3), np.uint8, seed=seed)
    return mipwarp.warpPerspective(src, to_source, dsize, flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)


def whole_call(seed):
    src = random_image((40, 48, 3), np.uint8, seed=seed)
    return mipwarp.warpAffine(src, TURN, (48, 40), flags=cv2.INTER_CUBIC)


def nearest(seed):
    src = random_image((40, 48), np.uint8, seed=seed)
    return mipwarp.warpAffine(src, TURN, (48, 40), flags=cv2.INTER_NEAREST, borderMode=cv2.BORDER_TRANSPARENT)


@pytest.mark.parametrize("call", [partly_magnified, whole_call, nearest])
def test_cv2_path_from_several_threads_gives_the_serial_results(call):
    seeds = list(range(24))
    serial = [call(s) for s in seeds]
    with ThreadPoolExecutor(max_workers=6) as pool:
        for _ in range(3):
            together = list(pool.map(call, seeds))
            for a, b in zip(together, serial):
                np.testing.assert_array_equal(a, b)


def test_dst_that_is_src_gets_the_call_of_a_separate_dst():
    # The region is warped into dst before the filter reads src: where dst is
    # src, a destination apart takes them, then dst.
    to_source = np.float64([[1.3, 0.1, 2], [0.05, 1.25, 1], [0.004, 0.003, 1]])
    src = random_image((60, 80, 3), np.uint8, seed=5)
    flags = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP
    expected = mipwarp.warpPerspective(src, to_source, (80, 60), flags=flags)
    same = src.copy()
    out = mipwarp.warpPerspective(same, to_source, (80, 60), same, flags=flags)
    assert out is same
    np.testing.assert_array_equal(same, expected)
