"""mipwarp against cv2 (pip's opencv-python-headless 5.1) wherever filtering is
not involved: INTER_NEAREST to the bit, magnification within OpenCV's 1/32
coordinate grid, constants kept exactly, a singular M rendered as cv2 renders
it, and every form cv2 takes. tests/test_cv2_parity.cpp holds the same facts
against the OpenCV the C++ library links; docs/cv2_parity.md says how cv2
computes each of them. Deterministic: fixed seeds, no hypothesis.
"""

import platform

import cv2
import numpy as np
import pytest

import mipwarp

BORDERS = [cv2.BORDER_CONSTANT, cv2.BORDER_REPLICATE, cv2.BORDER_REFLECT, cv2.BORDER_REFLECT_101,
           cv2.BORDER_WRAP, cv2.BORDER_TRANSPARENT]
INTERPOLATIONS = [cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_CUBIC, cv2.INTER_LANCZOS4, cv2.INTER_AREA]
DTYPES = [np.uint8, np.uint16, np.int16, np.float32, np.float64]
FILTERS = [mipwarp.FILTER_GAUSSIAN, mipwarp.FILTER_TRILINEAR, mipwarp.FILTER_EWA]


def scale_about(s, c):
    return np.array([[s, 0, c * (1 - s)], [0, s, c * (1 - s)], [0, 0, 1.0]])


def shaped(plane, channels):
    """`plane` (h, w) repeated into `channels` channels; (h, w) for one."""
    return plane if channels == 1 else np.repeat(plane[:, :, None], channels, axis=2)


@pytest.fixture
def without_ipp():
    """cv2 with its IPP calls off: OpenCV's own arithmetic (see ipp_takes)."""
    was = cv2.ipp.useIPP()
    cv2.ipp.setUseIPP(False)
    yield
    cv2.ipp.setUseIPP(was)


# ---------------------------------------------------------------- constants

ODD_VALUES = {np.uint8: 173, np.uint16: 40009, np.int16: -12345, np.float32: 0.7, np.float64: 0.1 + 1 / 3}
CONSTANT_WARPS = [
    np.array([[2.7, 0.3, -4], [-0.2, 2.4, -3], [0.002, 0.001, 1]]),                             # magnified
    np.array([[np.cos(0.5), -np.sin(0.5), 6], [np.sin(0.5), np.cos(0.5), -4], [0, 0, 1]]),     # 1:1 rotated
    np.array([[0.3, 0.05, 2], [-0.04, 0.35, 1], [0.004, 0.002, 1]]),                            # minified
]


@pytest.mark.parametrize("dtype", DTYPES, ids=lambda d: d.__name__)
@pytest.mark.parametrize("channels", [1, 3, 4, 6])
def test_constant_image_stays_exactly_constant(dtype, channels):
    # Every border mode x interpolation x warp x filter, the border value (and
    # what BORDER_TRANSPARENT leaves) equal to the constant: exactly it, as cv2
    # keeps it (the sums are relative to a texel, weighted_sum-inl.h).
    value = ODD_VALUES[dtype]
    src = np.full((19, 23) if channels == 1 else (19, 23, channels), value, dtype)
    for border in BORDERS:
        for flags in INTERPOLATIONS:
            for M in CONSTANT_WARPS:
                for f in FILTERS:
                    dst = np.full((17, 21) + src.shape[2:], value, dtype)
                    out = mipwarp.warpPerspective(src, M, (21, 17), dst, flags, border, (value,) * 4, filter=f)
                    assert (out == dtype(value)).all(), (border, flags, M, f)


def test_float64_ones_rotated_stay_one():
    # The case: 167,462 pixels differed from 1 before (float32 geometry).
    R = cv2.getRotationMatrix2D((255.5, 255.5), 30, 1.0)
    out = mipwarp.warpAffine(np.ones((512, 512)), R, (512, 512), borderMode=cv2.BORDER_REPLICATE)
    assert (out == 1.0).all()


# ---------------------------------------------------------------- magnification

@pytest.mark.parametrize("dtype", DTYPES, ids=lambda d: d.__name__)
@pytest.mark.parametrize("channels", [1, 3, 6])
def test_magnification_matches_cv2_within_its_coordinate_grid(dtype, channels):
    # cv2 rounds its points to 1/32 texel (where it does not compute them in
    # float32 outright): each lies within 1/64 of the true one per axis, so
    # its value within (|dI/dx| + |dI/dy|) / 64 of the interpolant's. I = c +
    # a sin(pi (x + 1/2) / W) sin(2 pi (y + 1/2) / H) vanishes on the border,
    # so every mode extends it continuously (BORDER_CONSTANT with c), with a
    # gradient of at most G = a pi / W + 2 a pi / H; its interpolants stay
    # well within twice that: 2 G / 64, plus a level per side's rounding.
    H, W, c, a = 32, 40, 120.0, 100.0
    G = a * np.pi / W + 2 * a * np.pi / H
    scale = {np.uint16: 257.0, np.int16: -100.0, np.float32: 1 / 255, np.float64: 1 / 255}.get(dtype, 1.0)
    y, x = np.mgrid[0:H, 0:W]
    plane = scale * (c + a * np.sin(np.pi * (x + 0.5) / W) * np.sin(2 * np.pi * (y + 0.5) / H))
    if np.issubdtype(dtype, np.integer):
        plane = plane.round()
    src = shaped(plane.astype(dtype), channels)
    tolerance = 2 * G * abs(scale) / 64 + (1 if np.issubdtype(dtype, np.integer) else 0)
    zoom = np.array([[2.6, 0.25, 1.3], [-0.2, 2.45, 0.6], [0.0006, 0.0004, 1]])
    for border in BORDERS[:-1]:
        for flags in [cv2.INTER_LINEAR, cv2.INTER_CUBIC, cv2.INTER_LANCZOS4, cv2.INTER_AREA]:
            if channels > 4 and flags in (cv2.INTER_CUBIC, cv2.INTER_LANCZOS4):
                continue  # cv2 takes only nearest and linear beyond 4 channels
            bv = (scale * c,) * 4
            ours = mipwarp.warpPerspective(src, zoom, (110, 90), None, flags, border, bv).astype(np.float64)
            theirs = cv2.warpPerspective(src, zoom, (110, 90), None, flags, border, bv).astype(np.float64)
            assert np.abs(ours - theirs).max() <= tolerance, (border, flags)


# ---------------------------------------------------------------- INTER_NEAREST

def labels(shape, dtype, seed):
    return (np.random.default_rng(seed).integers(0, 4, shape) * 64).astype(dtype)


def nearest_matrices():
    rng = np.random.default_rng(7)
    ties = [scale_about(1.2, 10), scale_about(0.99, 50), scale_about(2.0, 10), scale_about(0.5, 7),
            np.array([[1, 0, 0.5], [0, 1, -2.5], [0, 0, 1.0]])]
    rotations = []
    for _ in range(4):
        a, s = rng.uniform(-3, 3), np.exp(rng.uniform(-1, 1))
        rotations.append(np.array([[s * np.cos(a), -s * np.sin(a), rng.uniform(-20, 20)],
                                   [s * np.sin(a), s * np.cos(a), rng.uniform(-20, 20)],
                                   [rng.uniform(-3e-3, 3e-3), rng.uniform(-3e-3, 3e-3), 1]]))
    return ties, rotations


def nearest_pair(src, M, dsize, flags, border, affine):
    dst = np.full((dsize[1], dsize[0]) + src.shape[2:], 7, src.dtype)
    bv = (5, 6, 7, 8)
    if affine:
        return (mipwarp.warpAffine(src, M[:2], dsize, dst.copy(), flags, border, bv),
                cv2.warpAffine(src, M[:2], dsize, dst.copy(), flags, border, bv))
    return (mipwarp.warpPerspective(src, M, dsize, dst.copy(), flags, border, bv),
            cv2.warpPerspective(src, M, dsize, dst.copy(), flags, border, bv))


@pytest.mark.parametrize("dtype", DTYPES, ids=lambda d: d.__name__)
@pytest.mark.parametrize("channels", [1, 2, 3, 4, 6])
def test_nearest_is_cv2s_to_the_bit(dtype, channels, without_ipp):
    # Ties included: points on exact halves (scale 1.2 and 2 about a centre,
    # half-texel shifts), where the rounding mode and every operation's
    # rounding decide; every border mode, with and without WARP_INVERSE_MAP.
    ties, rotations = nearest_matrices()
    src = labels((47, 61) if channels == 1 else (47, 61, channels), dtype, 3)
    for M in ties + rotations:
        for border in BORDERS:
            for inverse in (0, cv2.WARP_INVERSE_MAP):
                for affine in (False, True):
                    for dsize in ((70, 52), (37, 25)):  # whole vector blocks and a scalar tail
                        ours, theirs = nearest_pair(src, M, dsize, cv2.INTER_NEAREST | inverse, border, affine)
                        np.testing.assert_array_equal(ours, theirs, err_msg=str((M, border, inverse, affine)))


def ipp_takes(dtype, channels, border, affine):
    """Whether cv2 5.1 hands INTER_NEAREST to Intel IPP (measured, IPP on):
    closed-source arithmetic that rounds exact halves up and some near ones
    otherwise (docs/cv2_parity.md)."""
    if border not in (cv2.BORDER_CONSTANT, cv2.BORDER_REPLICATE) or channels not in (1, 3, 4):
        return False
    if affine:
        return dtype in (np.uint8, np.uint16, np.int16, np.float32)
    return dtype == np.int16 or (dtype == np.float32 and channels == 1)


def distance_to_a_tie(M, dsize, affine):
    """Per destination pixel, how far its exact source point lies from the
    nearest half-integer along either axis, in texels."""
    Mi = np.vstack([cv2.invertAffineTransform(M[:2]), [0, 0, 1]]) if affine else np.linalg.inv(M)
    y, x = np.mgrid[0:dsize[1], 0:dsize[0]]
    h = np.tensordot(Mi, np.stack([x, y, np.ones_like(x)]).astype(np.float64), axes=1)
    u, v = h[0] / h[2], h[1] / h[2]
    return np.minimum(np.abs(u - np.floor(u) - 0.5), np.abs(v - np.floor(v) - 0.5))


@pytest.mark.parametrize("dtype", DTYPES, ids=lambda d: d.__name__)
def test_nearest_is_cv2s_with_ipp_but_where_ipp_rounds_a_tie(dtype):
    # cv2 as users run it (IPP on): to the bit on every warp IPP does not
    # take. On those it takes, a pixel may differ only where its point lies
    # within 2^-10 texel of a half: IPP's points behave as if held to about
    # that precision, and it rounds exact halves up where OpenCV rounds them to
    # even (measured on 44 random warps: 4.9e-5 of the pixels differ, at most
    # 9.0e-4 from a half; on tie-heavy warps 18% of the pixels).
    if platform.machine() not in ("x86_64", "AMD64"):
        pytest.skip(f"cv2 has IPP on x86-64 only, not on {platform.machine()}")
    ties, rotations = nearest_matrices()
    assert cv2.ipp.useIPP()
    for channels in (1, 3, 4, 6):
        src = labels((47, 61) if channels == 1 else (47, 61, channels), dtype, 5)
        for border in BORDERS:
            for affine in (False, True):
                for M in ties + rotations:
                    ours, theirs = nearest_pair(src, M, (70, 52), cv2.INTER_NEAREST, border, affine)
                    if not ipp_takes(dtype, channels, border, affine):
                        np.testing.assert_array_equal(ours, theirs, err_msg=str((channels, M, border, affine)))
                        continue
                    differ = (ours != theirs).reshape(52, 70, -1).any(axis=2)
                    assert (distance_to_a_tie(M, (70, 52), affine)[differ] < 2**-10).all(), (channels, M, border)


@pytest.mark.parametrize("dtype", DTYPES, ids=lambda d: d.__name__)
@pytest.mark.parametrize("channels", [1, 2, 3, 4, 6])
def test_nearest_remap_is_cv2s_to_the_bit(dtype, channels, without_ipp):
    # Points on quarter texels (exact halves among them), a few far outside
    # (40000.5 saturates to 32767 in the 16-bit points of cv2's double kernels),
    # in each of cv2.remap's map formats.
    rng = np.random.default_rng(5)
    mapx = (rng.integers(-200, 200, (30, 50)) / 4).astype(np.float32)
    mapy = (rng.integers(-200, 200, (30, 50)) / 4).astype(np.float32)
    mapx[0, :3] = [40000.5, -40000.5, 1e9]
    fixed, index = cv2.convertMaps(mapx, mapy, cv2.CV_16SC2)
    fixed_alone, _ = cv2.convertMaps(mapx, mapy, cv2.CV_16SC2, nninterpolation=True)
    src = labels((37, 45) if channels == 1 else (37, 45, channels), dtype, 9)
    for map1, map2 in ((mapx, mapy), (np.dstack([mapx, mapy]), None), (fixed, index), (fixed_alone, None)):
        for border in BORDERS:
            dst = np.full((30, 50) + src.shape[2:], 7, dtype)
            ours = mipwarp.remap(src, map1, map2, cv2.INTER_NEAREST, dst.copy(), border, (5, 6, 7, 8))
            theirs = cv2.remap(src, map1, map2, cv2.INTER_NEAREST, dst.copy(), border, (5, 6, 7, 8))
            np.testing.assert_array_equal(ours, theirs, err_msg=str((map1.dtype, border)))


def test_label_map_scaled_by_099_stays_a_label_map():
    # The mask: 26 values and 82% of pixels not a label before.
    mask = labels((100, 100), np.uint8, 1)
    for flags in (cv2.INTER_NEAREST, cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP):
        for f in FILTERS:
            out = mipwarp.warpPerspective(mask, scale_about(0.99, 50), (100, 100), flags=flags, filter=f)
            assert set(np.unique(out)) <= {0, 64, 128, 192}
            np.testing.assert_array_equal(out, cv2.warpPerspective(mask, scale_about(0.99, 50), (100, 100),
                                                                   flags=flags))


# ---------------------------------------------------------------- singular M

GRID_ELASTIC_CELL = cv2.getPerspectiveTransform(np.float32([[20, 0], [30, 0], [30, 10], [20, 10]]),
                                                np.float32([[20, 0], [30, 0], [29, 16], [29, 16]]))
SINGULAR = [np.zeros((3, 3)), np.array([[1, 1, 2], [1, 1, 2], [1, 1, 2.0]]),
            np.array([[1, 2, 3], [2, 4, 6], [0, 0, 1.0]]), GRID_ELASTIC_CELL]


@pytest.mark.parametrize("dtype", [np.uint8, np.float32, np.float64], ids=lambda d: d.__name__)
def test_singular_matrix_is_warped_as_cv2_warps_it(dtype):
    # No error: M inverted as cv2 inverts it, the zero matrix where it is
    # exactly singular. Nearest to the bit; the other flags finite, and cv2's
    # value where cv2's own pixels are defined by the map alone: every pixel
    # at infinity (the border value) or collapsed onto one point.
    img = (np.random.default_rng(0).random((40, 50, 3)) * 200 + 20).astype(dtype)
    for M in SINGULAR:
        for inverse in (0, cv2.WARP_INVERSE_MAP):
            for border in BORDERS:
                dst = np.full_like(img, 7)
                ours = mipwarp.warpPerspective(img, M, (50, 40), dst.copy(), cv2.INTER_NEAREST | inverse, border, 3)
                theirs = cv2.warpPerspective(img, M, (50, 40), dst.copy(), cv2.INTER_NEAREST | inverse, border, 3)
                if not (dtype == np.uint8 and border not in (cv2.BORDER_CONSTANT, cv2.BORDER_TRANSPARENT)
                        and M is SINGULAR[0]):
                    # (cv2's float32 kernels turn 0 / 0 into a point that the other
                    # modes fold by int overflow; mipwarp's fold differs: see the docs.)
                    np.testing.assert_array_equal(ours, theirs, err_msg=str((M, inverse, border)))
                for flags in (cv2.INTER_LINEAR, cv2.INTER_CUBIC, cv2.INTER_LANCZOS4):
                    for f in FILTERS:
                        out = mipwarp.warpPerspective(img, M, (50, 40), None, flags | inverse, border, 3, filter=f)
                        assert np.isfinite(out.astype(np.float64)).all()
    # An exactly singular homography puts every pixel at infinity: the border
    # value, as cv2's float32 kernels give it (its double ones, for float64,
    # read src(0, 0) for every pixel: 1 / w = 0 there).
    zero = mipwarp.warpPerspective(img, np.zeros((3, 3)), (50, 40), borderValue=(3, 3, 3))
    assert (zero == 3).all()
    if dtype != np.float64:
        np.testing.assert_array_equal(zero, cv2.warpPerspective(img, np.zeros((3, 3)), (50, 40),
                                                                borderValue=(3, 3, 3)))
    rank1 = SINGULAR[1]
    np.testing.assert_array_equal(
        mipwarp.warpPerspective(img, rank1, (50, 40), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP),
        cv2.warpPerspective(img, rank1, (50, 40), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP))
    for A in (np.array([[1.0, 2, 0], [2, 4, 0]]), np.zeros((2, 3))):
        for flags in (cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_CUBIC):
            np.testing.assert_array_equal(mipwarp.warpAffine(img, A, (50, 40), flags=flags),
                                          cv2.warpAffine(img, A, (50, 40), flags=flags))


def test_grid_elastic_cell_matches_cv2_inside_its_quad():
    # GridElasticDeform keeps each cell's warp inside the cell's destination
    # quad: there, where the map is in front of the camera, cv2's pixels.
    img = (np.random.default_rng(1).random((40, 50, 3)) * 255).astype(np.uint8)
    quad = np.zeros((40, 50), np.uint8)
    cv2.fillConvexPoly(quad, np.int32([[20, 0], [30, 0], [29, 16], [29, 16]]), 255)
    Mi = cv2.invert(GRID_ELASTIC_CELL)[1]
    y, x = np.mgrid[0:40, 0:50]
    front = (Mi[2, 0] * x + Mi[2, 1] * y + Mi[2, 2]) > 0
    inside = (quad > 0) & front
    assert inside.sum() > 90
    for flags in (cv2.INTER_NEAREST, cv2.INTER_LINEAR):
        ours = mipwarp.warpPerspective(img, GRID_ELASTIC_CELL, (50, 40), flags=flags).astype(int)
        theirs = cv2.warpPerspective(img, GRID_ELASTIC_CELL, (50, 40), flags=flags).astype(int)
        assert np.abs(ours - theirs)[inside].max() <= (0 if flags == cv2.INTER_NEAREST else 1)


# ---------------------------------------------------------------- forms cv2 takes

@pytest.mark.parametrize("dtype, channels", [(np.int16, 1), (np.int16, 3), (np.uint8, 6), (np.int16, 5),
                                             (np.float32, 6), (np.float64, 8)])
def test_takes_what_cv2_takes(dtype, channels):
    # int16, more than 4 channels, BORDER_ISOLATED (a warp never reads outside
    # its source, ROI or not; cv2 5.1 reads undefined memory or raises with
    # it): cv2's results where nothing is filtered (an integer translation,
    # exact points), and a many-channel warp equal to its channels warped alone.
    src = np.random.default_rng(2).integers(-100, 200, (26, 28, channels)).astype(dtype)
    src = src[:, :, 0] if channels == 1 else src
    shift = np.array([[1, 0, 3], [0, 1, -2.0]])
    for border in (cv2.BORDER_CONSTANT, cv2.BORDER_REFLECT_101, cv2.BORDER_WRAP,
                   cv2.BORDER_REPLICATE | cv2.BORDER_ISOLATED):
        for flags in (cv2.INTER_NEAREST, cv2.INTER_LINEAR):
            ours = mipwarp.warpAffine(src, shift, (30, 24), None, flags, border, (1, 2, 3, 4))
            theirs = cv2.warpAffine(src, shift, (30, 24), None, flags, border & ~cv2.BORDER_ISOLATED, (1, 2, 3, 4))
            np.testing.assert_array_equal(ours, theirs, err_msg=str((border, flags)))
    pyramid = mipwarp.Mipmap(src)
    assert pyramid.level(1).dtype == dtype
    shrink = np.array([[0.31, 0.05, 2], [-0.03, 0.28, 1], [0.002, 0.001, 1]])
    if channels > 1:
        for f in FILTERS:
            whole = mipwarp.warpPerspective(pyramid, shrink, (30, 24), None, cv2.INTER_CUBIC, cv2.BORDER_CONSTANT,
                                            (1, 2, 3, 4), filter=f)
            for c in range(channels):
                alone = mipwarp.warpPerspective(np.ascontiguousarray(src[:, :, c]), shrink, (30, 24), None,
                                                cv2.INTER_CUBIC, cv2.BORDER_CONSTANT, (1, 2, 3, 4)[c % 4],
                                                filter=f)
                np.testing.assert_array_equal(whole[:, :, c], alone)
