"""Bad arguments raise TypeError (wrong type or dtype) or ValueError (wrong
shape or value) with a message naming the argument; never a crash or None."""

import numpy as np
import pytest

import mipwarp
from helpers import random_image

SRC = random_image((20, 30, 3), np.uint8)
H = np.eye(3)


def warp(*args, **kwargs):
    return mipwarp.warpPerspective(*args, **kwargs)


@pytest.mark.parametrize("args, kwargs, error, words", [
    # src
    ((None, H, (30, 20)), {}, TypeError, "src must be a numpy array"),
    (([[1, 2], [3, 4]], H, (30, 20)), {}, TypeError, "got list"),
    ((SRC.astype(np.int32), H, (30, 20)), {}, TypeError, "dtype int32"),
    ((SRC.astype(np.float16), H, (30, 20)), {}, TypeError, "dtype float16"),
    ((SRC.astype(bool), H, (30, 20)), {}, TypeError, "dtype bool"),
    ((SRC.astype(object), H, (30, 20)), {}, TypeError, "dtype object"),
    ((SRC[:, :, 0].ravel(), H, (30, 20)), {}, ValueError, "shaped (h, w) or (h, w, c)"),
    ((SRC[None], H, (30, 20)), {}, ValueError, "4 dimensions"),
    ((np.zeros((4, 5, 513), np.uint8), H, (30, 20)), {}, ValueError, "1 to 512 channels"),
    ((np.zeros((0, 30, 3), np.uint8), H, (30, 20)), {}, ValueError, "rows and columns"),
    # M
    ((SRC, None, (30, 20)), {}, TypeError, "M must hold real numbers"),
    ((SRC, "abc", (30, 20)), {}, TypeError, "M must hold real numbers"),
    ((SRC, np.eye(3) * 1j, (30, 20)), {}, TypeError, "complex"),
    ((SRC, [[1, 0], [0, 1, 0]], (30, 20)), {}, ValueError, "M must be a matrix of numbers"),
    ((SRC, np.ones(9), (30, 20)), {}, ValueError, "M must be a 2-D matrix"),
    ((SRC, np.eye(2), (30, 20)), {}, ValueError, "M must be 3x3"),
    ((SRC, np.eye(3)[:2], (30, 20)), {}, ValueError, "M must be 3x3"),
    ((SRC, np.full((3, 3), np.nan), (30, 20)), {}, ValueError, "finite"),
    # dsize
    ((SRC, H, 30), {}, TypeError, "dsize must be a (width, height) pair"),
    ((SRC, H, "ab"), {}, TypeError, "dsize"),
    ((SRC, H, (30.5, 20)), {}, TypeError, "dsize"),
    ((SRC, H, (30,)), {}, ValueError, "dsize"),
    ((SRC, H, (30, 20, 1)), {}, ValueError, "dsize"),
    # dst (one of another shape or dtype is replaced, as in cv2: tests/python/test_dropin.py)
    ((SRC, H, (30, 20), [[0]]), {}, TypeError, "dst must be a numpy array"),
    ((SRC, H, (30, 20), np.zeros((20, 30, 3), np.uint8)[::-1]), {}, ValueError, "row by row"),
    ((SRC, H, (30, 20), np.broadcast_to(np.zeros((1, 30, 3), np.uint8), (20, 30, 3))), {}, ValueError,
     "writable"),
    # flags, borderMode, borderValue
    ((SRC, H, (30, 20)), {"flags": 7}, ValueError, "unknown interpolation"),
    ((SRC, H, (30, 20)), {"flags": 1 << 10}, ValueError, "flags may only combine"),
    ((SRC, H, (30, 20)), {"flags": 1.0}, TypeError, "flags must be an INTER_* integer"),
    ((SRC, H, (30, 20)), {"borderMode": 7 | 16}, ValueError, "borderMode must be"),
    ((SRC, H, (30, 20)), {"borderMode": "wrap"}, TypeError, "borderMode must be a BORDER_* integer"),
    ((SRC, H, (30, 20)), {"borderValue": "white"}, TypeError, "borderValue must be a number"),
    ((SRC, H, (30, 20)), {"borderValue": (1, "a")}, TypeError, "borderValue"),
    ((SRC, H, (30, 20)), {"borderValue": (None,)}, TypeError, "borderValue"),
    ((SRC, H, (30, 20)), {"borderValue": (1, 2, 3, 4, 5)}, ValueError, "up to 4 numbers"),
    # filter options
    ((SRC, H, (30, 20)), {"filter": 4}, ValueError, "filter must be FILTER_GAUSSIAN, FILTER_TRILINEAR, FILTER_EWA or FILTER_PREFILTER, got 4"),
    ((SRC, H, (30, 20)), {"texels": 0}, ValueError, "texels must be in [1, 1024], got 0"),
    ((SRC, H, (30, 20)), {"texels": 2000}, ValueError, "texels must be in [1, 1024], got 2000"),
    ((SRC, H, (30, 20)), {"texels": 8.5}, TypeError, "texels must be of type int"),
    ((SRC, H, (30, 20)), {"alpha": -1.0}, ValueError, "alpha must be a finite number in [0, 32], got -1"),
    ((SRC, H, (30, 20)), {"alpha": float("nan")}, ValueError, "alpha must be a finite number in [0, 32], got nan"),
    ((SRC, H, (30, 20)), {"alpha": "2"}, TypeError, "alpha must be of type float"),
    ((SRC, H, (30, 20)), {"lod": 2}, ValueError, "lod must be LOD_PAPER or LOD_AREA, got 2"),
    ((SRC, H, (30, 20)), {"texel": 8}, TypeError, "unexpected keyword argument 'texel'"),
    ((SRC, H, (30, 20), None, 1, 0, 0, 0), {}, TypeError, "incompatible function arguments"),
])
def test_bad_argument(args, kwargs, error, words):
    with pytest.raises(error) as raised:
        warp(*args, **kwargs)
    assert words in str(raised.value)


def test_affine_wants_2x3():
    with pytest.raises(ValueError, match="M must be 2x3"):
        mipwarp.warpAffine(SRC, np.eye(3), (30, 20))


def test_bad_mipmap_arguments():
    with pytest.raises(TypeError, match="src must be a numpy array"):
        mipwarp.Mipmap([1, 2, 3])
    with pytest.raises(TypeError, match="dtype int8"):
        mipwarp.Mipmap(np.zeros((4, 4), np.int8))
    with pytest.raises(ValueError, match="1 to 512 channels"):
        mipwarp.Mipmap(np.zeros((4, 4, 513), np.uint8))
    pyramid = mipwarp.Mipmap(SRC)
    with pytest.raises(ValueError, match="index must be below levels"):
        pyramid.level(pyramid.levels)
    with pytest.raises(ValueError, match="index must not be negative"):
        pyramid.level(-1)
    with pytest.raises(TypeError, match="incompatible function arguments"):
        pyramid.level("0")



@pytest.mark.parametrize("levels, error, words", [
    ("levels", TypeError, "levels must be a sequence of arrays"),
    (SRC, TypeError, "Mipmap(src) builds the pyramid of one image), got an array of dtype uint8"),
    ([], ValueError, "the list of levels is empty"),
    ([SRC, [[1]]], TypeError, "levels[1] must be a numpy array"),
    ([SRC, np.zeros((10, 15, 3), np.int8)], TypeError, "levels[1] must be a numpy array of dtype"),
    ([SRC, np.zeros((10, 15, 3), np.uint16)], ValueError, "level 1 has type CV_16UC3 but level 0 has type CV_8UC3"),
    ([SRC, np.zeros((10, 15, 4), np.uint8)], ValueError, "level 1 has type CV_8UC4"),
    # maketx rounds 15x10 down to 7x5
    ([SRC, np.zeros((10, 15, 3), np.uint8), np.zeros((5, 7, 3), np.uint8)], ValueError,
     "level 2 is 7x5 but must be 8x5, half of level 1 (15x10) rounded up"),
    ([SRC, np.zeros((10, 15, 3), np.uint8)], ValueError, "the last level (1) is 15x10; the pyramid must end at 1x1"),
    ([np.zeros((1, 1), np.uint8)] * 2, ValueError, "level 0 is 1x1 but 1 more levels follow it"),
])
def test_bad_mipmap_levels(levels, error, words):
    with pytest.raises(error) as raised:
        mipwarp.Mipmap.fromLevels(levels)
    assert words in str(raised.value)


@pytest.mark.parametrize("kwargs, message", [
    ({"texels": 0}, "mipwarp: texels must be in [1, 1024], got 0"),
    ({"alpha": 40.0}, "mipwarp: alpha must be a finite number in [0, 32], got 40"),
    ({"filter": 9}, "mipwarp: filter must be FILTER_GAUSSIAN, FILTER_TRILINEAR, FILTER_EWA or FILTER_PREFILTER, got 9"),
    ({"borderMode": 77}, "mipwarp: borderMode must be BORDER_CONSTANT, BORDER_REPLICATE, BORDER_REFLECT, "
                         "BORDER_REFLECT_101, BORDER_WRAP or BORDER_TRANSPARENT, optionally | BORDER_ISOLATED, got 77"),
])
def test_a_rejected_value_is_one_line_naming_the_keyword(kwargs, message):
    """As numpy and cv2's Python-side checks say it: the keyword and the value, not the C++ check's expression."""
    with pytest.raises(ValueError) as raised:
        warp(SRC, H, (30, 20), **kwargs)
    assert str(raised.value) == message


def test_a_destination_too_large_names_dsize():
    # A shrink, which the footprint filter renders (its rows' buffers are what
    # a 10^9-pixel row cannot hold; OpenCV's own warp of an identity can).
    shrink = np.diag([0.5, 0.5, 1.0])
    for dsize in [(10**9, 1), (100000, 100000)]:
        with pytest.raises(MemoryError, match=f"dsize {dsize[0]}x{dsize[1]}: "):
            warp(SRC, shrink, dsize)
