"""Reliability from Python, mirroring tests/test_reliability.cpp: the bad
inputs that test_errors.py leaves out, degenerate geometry, NaN and Inf
texels, tiny and long textures, one Mipmap shared by many threads, and
results that do not depend on the thread count or the run."""

from concurrent.futures import ThreadPoolExecutor

import cv2
import numpy as np
import pytest

import mipwarp
from helpers import DTYPES, random_image, scaling

FILTERS = [mipwarp.FILTER_GAUSSIAN, mipwarp.FILTER_TRILINEAR, mipwarp.FILTER_EWA]
BORDERS = [cv2.BORDER_CONSTANT, cv2.BORDER_REPLICATE, cv2.BORDER_REFLECT, cv2.BORDER_REFLECT_101,
           cv2.BORDER_WRAP, cv2.BORDER_TRANSPARENT]
SRC = random_image((12, 16, 3), np.uint8)
EYE = np.eye(3)
MAP = np.ones((4, 4, 2), np.float32)


def perspective(*args, **kwargs):
    return lambda: mipwarp.warpPerspective(*args, **kwargs)


def affine(M):
    return lambda: mipwarp.warpAffine(SRC, M, (8, 8))


def remap(map1, map2=None, interpolation=cv2.INTER_LINEAR, **kwargs):
    return lambda: mipwarp.remap(SRC, map1, map2, interpolation, **kwargs)


def remap_into_its_map():
    xs, ys = np.ones((4, 4), np.float32), np.ones((4, 4), np.float32)
    return mipwarp.remap(np.ones((4, 4), np.float32), xs, ys, cv2.INTER_LINEAR, xs)


# (label, call, error, words in the message): none of them is in test_errors.py.
BAD_INPUTS = [
    # 2^41 bytes: more than this machine holds.
    ("dsize too large to allocate", perspective(np.ones((4, 4), np.uint8), EYE, (1 << 20, 1 << 21)),
     MemoryError, "dsize"),
    ("dsize bytes overflow", perspective(np.ones((4, 4, 4), np.float64), EYE, (2**31 - 1, 2**31 - 1)),
     MemoryError, "dsize"),
    ("empty columns", perspective(np.zeros((4, 0), np.uint8), EYE, (8, 8)), ValueError, "src"),
    ("M +Inf", perspective(SRC, np.diag([1.0, np.inf, 1.0]), (8, 8)), ValueError, "finite"),
    ("M -Inf float32", perspective(SRC, np.array([[1, 0, 0], [0, 1, 0], [-np.inf, 0, 1]], np.float32), (8, 8)),
     ValueError, "finite"),
    ("M one NaN", perspective(SRC, np.array([[1, 0, np.nan], [0, 1, 0], [0, 0, 1]]), (8, 8)),
     ValueError, "finite"),
    ("M 4x4", perspective(SRC, np.eye(4), (8, 8)), ValueError, "M must be 3x3"),
    ("affine NaN", affine(np.array([[1.0, 0, np.nan], [0, 1, 0]])), ValueError, "finite"),
    ("affine 3x2", affine(np.ones((3, 2))), ValueError, "M must be 2x3"),
    ("texels negative", perspective(SRC, EYE, (8, 8), texels=-5), ValueError, "texels"),
    ("alpha +Inf", perspective(SRC, EYE, (8, 8), alpha=float("inf")), ValueError, "alpha"),
    ("alpha above 32", perspective(SRC, EYE, (8, 8), alpha=32.5), ValueError, "alpha"),
    ("filter negative", perspective(SRC, EYE, (8, 8), filter=-1), ValueError, "filter"),
    ("lod negative", perspective(SRC, EYE, (8, 8), lod=-1), ValueError, "lod"),
    ("borderMode negative", perspective(SRC, EYE, (8, 8), borderMode=-1), ValueError, "borderMode"),
    ("borderMode 6", perspective(SRC, EYE, (8, 8), borderMode=6), ValueError, "borderMode"),
    ("borderMode 6 | ISOLATED", perspective(SRC, EYE, (8, 8), borderMode=6 | cv2.BORDER_ISOLATED), ValueError,
     "borderMode"),
    ("flags negative", perspective(SRC, EYE, (8, 8), flags=-1), ValueError, "flags"),
    ("flags WARP_POLAR_LOG", perspective(SRC, EYE, (8, 8), flags=cv2.WARP_POLAR_LOG), ValueError, "flags"),
    ("Mipmap empty", lambda: mipwarp.Mipmap(np.zeros((0, 4), np.uint8)), ValueError, "src"),
    ("Mipmap float16", lambda: mipwarp.Mipmap(np.zeros((4, 4), np.float16)), TypeError, "float16"),
    ("pyramid, NaN in M", lambda: mipwarp.warpPerspective(mipwarp.Mipmap(SRC), np.diag([1.0, np.nan, 1.0]), (4, 4)),
     ValueError, "finite"),
    ("pyramid, bad texels", lambda: mipwarp.warpPerspective(mipwarp.Mipmap(SRC), EYE, (4, 4), texels=0),
     ValueError, "texels"),
    ("remap map1 with no rows", remap(np.zeros((0, 4, 2), np.float32)), ValueError, "map1"),
    ("remap map1 with no columns", remap(np.zeros((4, 0, 2), np.float32)), ValueError, "map1"),
    ("remap map1 with no channels", remap(np.zeros((4, 4, 0), np.float32)), ValueError, "map1"),
    ("remap empty map2", remap(np.ones((4, 4), np.float32), np.zeros((0, 4), np.float32)), ValueError, "map2"),
    ("remap map2 size", remap(np.ones((4, 4), np.float32), np.ones((4, 5), np.float32)), ValueError, "map2"),
    ("remap map float64", remap(np.ones((4, 4, 2))), TypeError, "map1"),
    ("remap map1 alone one channel", remap(np.ones((4, 4), np.float32)), ValueError,
     "unsupported maps CV_32FC1 and empty"),
    ("remap interpolation | WARP_INVERSE_MAP", remap(MAP, None, cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP),
     ValueError, "interpolation"),
    ("remap interpolation 7", remap(MAP, None, 7), ValueError, "interpolation"),
    ("remap borderMode 9", remap(MAP, None, cv2.INTER_LINEAR, borderMode=9), ValueError, "borderMode"),
    ("remap texels 2000", remap(MAP, None, cv2.INTER_LINEAR, texels=2000), ValueError, "texels"),
    ("remap into its own map", remap_into_its_map, ValueError, "dst"),
]


@pytest.mark.parametrize("call, error, words", [
    pytest.param(call, error, words, id=label) for label, call, error, words in BAD_INPUTS])
def test_bad_input(call, error, words):
    with pytest.raises(error) as raised:
        call()
    assert words in str(raised.value)


# ---------------------------------------------------------------- geometry

def assert_defined(toSource, dsize):
    """Every filter and border: finite, and inside [0, border] since INTER_LINEAR
    and all three filters take convex combinations of texels and the border value."""
    src = random_image((23, 37), np.float32)
    pyramid = mipwarp.Mipmap(src)
    border = 300.0
    for f in FILTERS:
        for mode in BORDERS:
            dst = np.full(dsize[::-1], border, np.float32)
            out = mipwarp.warpPerspective(pyramid, toSource, dsize, dst, cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                                          mode, border, filter=f)
            assert np.isfinite(out).all(), (f, mode)
            assert out.min() >= -1e-3 and out.max() <= border + 1e-3, (f, mode)


@pytest.mark.parametrize("toSource, dsize", [
    (np.array([[1, 0.3, -5], [0, 1, -3], [0, 0.04, -1.0]]), (48, 64)),       # horizon at row 25
    (np.array([[0.5, 0.1, 0], [0.05, 0.5, 0], [0.01, 0.02, -0.6]]), (64, 48)),  # tilted horizon
    (np.array([[1.0, 0, 0], [0, 1, 0], [0, 1, -9.75]]), (32, 24)),          # corners behind the camera
    (np.array([[1e4, 0, 0], [0, 1e-4, 5], [0, 0, 1]]), (16, 16)),           # 1e8:1 anisotropy
    (np.array([[1e-6, 0, 9.5], [0, 1e-6, 4.25], [0, 0, 1]]), (16, 16)),     # footprints of 1e-12 texels
    (np.diag([64000.0, 64000.0, 1.0]), (32, 32)),                           # the texture a million times over
], ids=["horizon", "tilted horizon", "fold", "anisotropy", "speck", "huge"])
def test_degenerate_geometry_is_defined(toSource, dsize):
    assert_defined(toSource, dsize)


def test_footprint_over_the_whole_texture_is_its_mean():
    src = random_image((64, 64), np.float32)
    for f in FILTERS:
        out = mipwarp.warpPerspective(src, np.diag([64000.0, 64000.0, 1.0]), (64, 64), None,
                                      cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP, cv2.BORDER_WRAP, filter=f, texels=1024)
        np.testing.assert_allclose(out, src.mean(), atol=1e-4)


# ---------------------------------------------------------------- textures

def test_nan_and_inf_stay_local():
    src = np.ones((64, 64), np.float32)
    src[40, 40], src[10, 50] = np.nan, np.inf
    bad = np.array([[40, 40], [50, 10]], np.float64)  # (x, y)
    ys, xs = np.mgrid[0:32, 0:32]
    centres = np.stack([2.0 * xs, 2.0 * ys], axis=-1)
    far = np.all(np.linalg.norm(centres[:, :, None, :] - bad, axis=-1) >= 16, axis=-1)
    for f in FILTERS:
        for interpolation in (cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_CUBIC, cv2.INTER_LANCZOS4):
            same = mipwarp.warpPerspective(src, EYE, (64, 64), None, interpolation, cv2.BORDER_REPLICATE, filter=f)
            np.testing.assert_array_equal(same, src)  # NaN where src is NaN, nowhere else
            half = mipwarp.warpPerspective(src, scaling(0.5), (32, 32), None, interpolation, cv2.BORDER_REPLICATE,
                                           filter=f)
            np.testing.assert_allclose(half[far], 1.0, atol=1e-6)


@pytest.mark.parametrize("shape", [(1, 1), (1, 17), (17, 1), (1, 2), (2, 1)])
def test_tiny_textures(shape):
    src = random_image(shape, np.uint8)
    pyramid = mipwarp.Mipmap(src)
    assert pyramid.level(pyramid.levels - 1).shape[:2] == (1, 1)
    for f in FILTERS:
        same = mipwarp.warpPerspective(pyramid, EYE, shape[::-1], None, cv2.INTER_LINEAR, cv2.BORDER_REPLICATE,
                                       filter=f)
        np.testing.assert_array_equal(same, src)
        H = np.array([[0.25, 0.1, 0], [0.05, 0.25, 0], [0.001, 0.002, 1]])
        out = mipwarp.warpPerspective(pyramid, H, (33, 21), None, cv2.INTER_LINEAR, cv2.BORDER_REFLECT, filter=f)
        assert src.min() <= out.min() and out.max() <= src.max()


@pytest.mark.parametrize("vertical", [False, True], ids=["1x40000", "40000x1"])
def test_sides_above_32767(vertical):
    # cv2.remap stops at 32767; a ramp f(x) = x halves to f(x) = 2x.
    n = 40000
    ramp = np.arange(n, dtype=np.float32)[None, :]
    halved = (2.0 * np.arange(n // 2, dtype=np.float32))[None, :]
    if vertical:
        ramp, halved = ramp.T.copy(), halved.T.copy()
    for f in FILTERS:
        same = mipwarp.warpPerspective(ramp, EYE, (0, 0), None, cv2.INTER_LINEAR, cv2.BORDER_REPLICATE, filter=f)
        np.testing.assert_array_equal(same, ramp)
        half = mipwarp.warpPerspective(ramp, scaling(0.5), halved.shape[::-1], None, cv2.INTER_LINEAR,
                                       cv2.BORDER_REPLICATE, filter=f)
        inner = (slice(2, -2), slice(None)) if vertical else (slice(None), slice(2, -2))
        # Float coordinates near 40000 are 1/256 apart, which tilts the weights a little.
        np.testing.assert_allclose(half[inner], halved[inner], atol=0.125)


# ---------------------------------------------------------------- threads

def jobs():
    maps = [np.array([[0.9, 0.2, 3], [-0.1, 0.8, 5], [0.001, 0.002, 1]]),
            np.array([[0.3, 0, 1], [0, 0.3, 2], [0, 0.004, 1]]),
            np.array([[2.5, 0.4, -20], [0.3, 2.1, -10], [0, 0, 1]]),
            np.array([[1, 0.3, -5], [0, 1, -3], [0.0, 0.02, -0.5]])]
    return [(M, (97 + 13 * i, 61 + 7 * i), f, BORDERS[i % len(BORDERS)])
            for i, (M, f) in enumerate((M, f) for M in maps for f in FILTERS)]


def run(pyramid, job):
    M, dsize, f, mode = job
    dst = np.full((dsize[1], dsize[0], 3), 17, pyramid.level(0).dtype)
    return mipwarp.warpPerspective(pyramid, M, dsize, dst, cv2.INTER_LINEAR, mode, (10, 20, 30), filter=f)


@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
def test_many_threads_on_one_mipmap(dtype):
    pyramid = mipwarp.Mipmap(random_image((157, 211, 3), dtype, seed=7))
    work = jobs() * 4
    expected = [run(pyramid, j) for j in work]
    with ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(lambda j: run(pyramid, j), work))
    for e, r in zip(expected, results):
        np.testing.assert_array_equal(r, e)


@pytest.mark.parametrize("dtype", DTYPES)
def test_same_bits_for_any_thread_count_and_run(dtype):
    src = random_image((203, 301, 3), dtype, seed=3)
    before = mipwarp.getNumThreads()
    try:
        mipwarp.setNumThreads(1)
        reference_levels = [mipwarp.Mipmap(src).level(k).copy() for k in range(mipwarp.Mipmap(src).levels)]
        reference = [run(mipwarp.Mipmap(src), j) for j in jobs()]
        for n in (2, 3, 8, 1):
            mipwarp.setNumThreads(n)
            for _ in range(2):
                pyramid = mipwarp.Mipmap(src)
                for k, level in enumerate(reference_levels):
                    np.testing.assert_array_equal(pyramid.level(k), level)
                for j, e in zip(jobs(), reference):
                    np.testing.assert_array_equal(run(pyramid, j), e)
    finally:
        mipwarp.setNumThreads(before)
