"""The forms of argument cv2 accepts and the shapes it returns, checked against
cv2 itself on integer shifts, where both give the source's pixels exactly."""

import cv2
import numpy as np
import pytest

import mipwarp
from helpers import random_image, translation

SHIFT = translation(3, 2)
DSIZE = (25, 15)
MAPS = np.meshgrid(np.arange(25, dtype=np.float32) - 3, np.arange(15, dtype=np.float32) - 2)

# (module, src) -> the output; a Mipmap for mipwarp in "Mipmap".
CALLS = {
    "warpPerspective": lambda m, src: m.warpPerspective(src, SHIFT, DSIZE),
    "warpAffine": lambda m, src: m.warpAffine(src, SHIFT[:2], DSIZE),
    "remap": lambda m, src: m.remap(src, *MAPS, cv2.INTER_LINEAR),
    "Mipmap": lambda m, src: m.warpPerspective(mipwarp.Mipmap(src) if m is mipwarp else src, SHIFT, DSIZE),
}


@pytest.mark.parametrize("shape", [(20, 30), (20, 30, 1), (20, 30, 2), (20, 30, 3), (20, 30, 4), (20, 30, 6)])
@pytest.mark.parametrize("call", CALLS)
def test_result_shape_is_cv2s(call, shape):
    # One channel comes back (h, w), whether src is (h, w) or (h, w, 1).
    src = random_image(shape, np.uint8)
    ours, theirs = CALLS[call](mipwarp, src), CALLS[call](cv2, src)
    assert ours.shape == theirs.shape
    np.testing.assert_array_equal(ours, theirs)


@pytest.mark.parametrize("src_shape, dst_shape, dst_dtype", [
    # These fit: filled and returned.
    ((20, 30), (15, 25), np.uint8),
    ((20, 30), (15, 25, 1), np.uint8),
    ((20, 30, 1), (15, 25), np.uint8),
    ((20, 30, 1), (15, 25, 1), np.uint8),
    ((20, 30, 3), (15, 25, 3), np.uint8),
    # These do not: left as they are, and a new array returned.
    ((20, 30), (15, 25), np.float32),
    ((20, 30, 3), (15, 25, 3), np.uint16),
    ((20, 30, 3), (15, 25, 3), np.int32),
    ((20, 30, 3), (15, 25), np.uint8),
    ((20, 30, 3), (15, 25, 4), np.uint8),
    ((20, 30, 3), (14, 25, 3), np.uint8),
    ((20, 30), (15, 25, 2), np.uint8),
])
@pytest.mark.parametrize("call", ["warpPerspective", "remap"])
def test_dst_is_used_as_cv2_uses_it(call, src_shape, dst_shape, dst_dtype):
    src = random_image(src_shape, np.uint8)
    seen = {}
    for m in (mipwarp, cv2):
        dst = np.zeros(dst_shape, dst_dtype)
        args = (src, SHIFT, DSIZE) if call == "warpPerspective" else (src, *MAPS, cv2.INTER_LINEAR)
        out = getattr(m, call)(*args, dst=dst)
        seen[m] = (out is dst, out.shape, out.dtype, bool(dst.any()), out)
    assert seen[mipwarp][:4] == seen[cv2][:4]
    np.testing.assert_array_equal(seen[mipwarp][4], seen[cv2][4])


@pytest.mark.parametrize("borderValue", [None, (), [], 200, 7.5, True, np.float64(9), (10,), (10, 20),
                                         [10, 20, 30], (10, 20, 30, 40), (1.5, 2.5), np.array([10.0, 20, 30])])
@pytest.mark.parametrize("shape", [(20, 30), (20, 30, 3)])
def test_border_value_forms_of_cv2(borderValue, shape):
    # None and () are 0; a number sets the first channel; missing channels are 0.
    src = random_image(shape, np.uint8)
    ours = mipwarp.warpAffine(src, SHIFT[:2], (35, 25), borderValue=borderValue)
    np.testing.assert_array_equal(ours, cv2.warpAffine(src, SHIFT[:2], (35, 25), borderValue=borderValue))


def test_none_means_the_default_as_in_cv2():
    src = random_image((20, 30, 3), np.uint8)
    H = np.array([[1.3, 0.1, 0.4], [0.0, 1.2, -0.3], [0.0, 0.0, 1.0]])  # subpixel: the flags matter
    for m in (mipwarp, cv2):
        defaults = m.warpPerspective(src, H, (0, 0), None, cv2.INTER_LINEAR, cv2.BORDER_CONSTANT, 0)
        np.testing.assert_array_equal(m.warpPerspective(src, H, None, None, None, None, None), defaults)
        defaults = m.warpAffine(src, H[:2], (0, 0), None, cv2.INTER_LINEAR, cv2.BORDER_CONSTANT, 0)
        np.testing.assert_array_equal(m.warpAffine(src, H[:2], None, None, None, None, None), defaults)
        # remap's interpolation has no default: None is 0, INTER_NEAREST.
        mapx, mapy = MAPS[0] * 1.1 + 0.3, MAPS[1] * 0.9 + 0.2
        nearest = m.remap(src, mapx, mapy, cv2.INTER_NEAREST, None, cv2.BORDER_CONSTANT, 0)
        np.testing.assert_array_equal(m.remap(src, mapx, mapy, None, None, None, None), nearest)


@pytest.mark.parametrize("dsize", [(0, 5), (5, 0), (-1, 5), (5, -3), (0, 0)])
@pytest.mark.parametrize("function", ["warpPerspective", "warpAffine"])
def test_a_dsize_with_a_side_of_zero_or_less_is_the_source_size(function, dsize):
    # cv2 takes Size::empty() (a side <= 0) as "the size of src".
    src = random_image((20, 30, 3), np.uint8)
    M = SHIFT if function == "warpPerspective" else SHIFT[:2]
    ours, theirs = getattr(mipwarp, function)(src, M, dsize), getattr(cv2, function)(src, M, dsize)
    assert ours.shape == theirs.shape == (20, 30, 3)
    np.testing.assert_array_equal(ours, theirs)


def test_matrix_with_a_trailing_axis_of_one():
    # cv2 reads an (r, c, 1) array as an r x c matrix.
    src = random_image((20, 30, 3), np.uint8)
    for m in (mipwarp, cv2):
        np.testing.assert_array_equal(m.warpAffine(src, SHIFT[:2, :, None], DSIZE), m.warpAffine(src, SHIFT[:2], DSIZE))
        np.testing.assert_array_equal(m.warpPerspective(src, SHIFT[:, :, None], DSIZE),
                                      m.warpPerspective(src, SHIFT, DSIZE))
