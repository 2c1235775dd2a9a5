"""mipwarp against cv2 where both must agree: no minification, so the
footprint filter reduces to cv2's interpolation on the source."""

import cv2
import numpy as np
import pytest

import mipwarp
from helpers import DTYPES, random_image, scaling, translation


def test_constants_are_cv2s():
    for name in ["INTER_NEAREST", "INTER_LINEAR", "INTER_CUBIC", "INTER_AREA", "INTER_LANCZOS4",
                 "INTER_LINEAR_EXACT", "INTER_NEAREST_EXACT", "WARP_INVERSE_MAP", "BORDER_CONSTANT",
                 "BORDER_REPLICATE", "BORDER_REFLECT", "BORDER_WRAP", "BORDER_REFLECT_101",
                 "BORDER_REFLECT101", "BORDER_DEFAULT", "BORDER_TRANSPARENT"]:
        assert getattr(mipwarp, name) == getattr(cv2, name), name
    assert (mipwarp.FILTER_GAUSSIAN, mipwarp.FILTER_TRILINEAR, mipwarp.FILTER_EWA) == (0, 1, 2)
    assert (mipwarp.LOD_PAPER, mipwarp.LOD_AREA) == (0, 1)


@pytest.mark.parametrize("dtype", DTYPES)
def test_identity_is_exact(dtype):
    src = random_image((37, 53, 3), dtype)
    out = mipwarp.warpPerspective(src, np.eye(3), (53, 37))
    assert out.dtype == src.dtype and out.shape == src.shape
    np.testing.assert_array_equal(out, src)
    # cv2 itself is exact only to float32 rounding in its last column.
    np.testing.assert_allclose(out, cv2.warpPerspective(src, np.eye(3), (53, 37)), rtol=0, atol=1e-6)


@pytest.mark.parametrize("dtype", DTYPES)
def test_translation_matches_cv2(dtype):
    # A subpixel shift: bilinear on level 0 in both. Rows and columns next to
    # the border are left out (cv2 blends the border value in with fixed-point weights).
    src = random_image((40, 50, 3), dtype)
    H = translation(2.25, -1.5)
    ours = mipwarp.warpPerspective(src, H, (50, 40)).astype(np.float64)
    theirs = cv2.warpPerspective(src, H, (50, 40)).astype(np.float64)
    tolerance = 1.0 if np.issubdtype(dtype, np.integer) else 1e-5
    np.testing.assert_allclose(ours[3:-3, 4:-4], theirs[3:-3, 4:-4], rtol=0, atol=tolerance)


@pytest.mark.parametrize("flags", [cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_CUBIC])
@pytest.mark.parametrize("scale", [1.5, 2.0, 3.7])
def test_magnification_matches_cv2(flags, scale):
    src = random_image((30, 40, 3), np.uint8)
    H = scaling(scale, 1.3, -0.7)
    dsize = (110, 90)
    ours = mipwarp.warpPerspective(src, H, dsize, flags=flags).astype(int)
    theirs = cv2.warpPerspective(src, H, dsize, flags=flags).astype(int)
    # cv2 rounds its fixed-point weights: one grey level.
    assert np.abs(ours - theirs)[8:-8, 8:-8].max() <= 1


def test_perspective_magnification_matches_cv2():
    src = random_image((40, 50, 3), np.float32)
    H = np.array([[2.0, 0.1, 1.0], [0.05, 2.2, 0.0], [0.001, 0.0005, 1.0]])
    ours = mipwarp.warpPerspective(src, H, (100, 80))
    theirs = cv2.warpPerspective(src, H, (100, 80))
    np.testing.assert_allclose(ours[4:-4, 4:-4], theirs[4:-4, 4:-4], rtol=0, atol=1e-4)


def test_warp_affine_matches_cv2():
    src = random_image((40, 50, 3), np.uint8)
    A = np.array([[2.0, 0.3, 1.3], [0.1, 2.0, -0.7]])
    ours = mipwarp.warpAffine(src, A, (100, 80)).astype(int)
    theirs = cv2.warpAffine(src, A, (100, 80)).astype(int)
    assert np.abs(ours - theirs)[8:-8, 8:-8].max() <= 1
    np.testing.assert_array_equal(ours, mipwarp.warpPerspective(src, np.vstack([A, [0, 0, 1]]), (100, 80)))


def test_inverse_map_flag():
    src = random_image((40, 50), np.float32)
    H = scaling(2.0, 1.3, -0.7)
    forward = mipwarp.warpPerspective(src, H, (100, 80))
    inverse = mipwarp.warpPerspective(src, np.linalg.inv(H), (100, 80),
                                      flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)
    np.testing.assert_allclose(inverse, forward, rtol=0, atol=1e-5)


def test_dsize_zero_means_size_of_src(image):
    assert mipwarp.warpPerspective(image, np.eye(3), (0, 0)).shape == image.shape


@pytest.mark.parametrize("borderValue", [200, (10, 20, 30), [7.0]])
def test_border_value_like_cv2(image, borderValue):
    # As in cv2, a number sets the first channel only, a sequence channel by channel.
    H = scaling(2.0)
    ours = mipwarp.warpPerspective(image, H, (160, 120), borderValue=borderValue)
    theirs = cv2.warpPerspective(image, H, (160, 120), borderValue=borderValue)
    np.testing.assert_array_equal(ours[110:, :], theirs[110:, :])
    np.testing.assert_array_equal(ours[:, 140:], theirs[:, 140:])


@pytest.mark.parametrize("border", [cv2.BORDER_REPLICATE, cv2.BORDER_REFLECT, cv2.BORDER_REFLECT_101,
                                    cv2.BORDER_WRAP])
def test_border_modes_like_cv2(image, border):
    H = scaling(1.5, -20.0, -10.0)
    ours = mipwarp.warpPerspective(image, H, (120, 90), borderMode=border).astype(int)
    theirs = cv2.warpPerspective(image, H, (120, 90), borderMode=border).astype(int)
    assert np.abs(ours - theirs).max() <= 1


def test_border_transparent_leaves_dst(image):
    dst = np.full((120, 160, 3), 77, np.uint8)
    out = mipwarp.warpPerspective(image, scaling(2.0), (160, 120), dst=dst, borderMode=cv2.BORDER_TRANSPARENT)
    assert out is dst
    assert (dst[110:, :] == 77).all() and (dst[:, 140:] == 77).all()
    fresh = mipwarp.warpPerspective(image, scaling(2.0), (160, 120), borderMode=cv2.BORDER_TRANSPARENT)
    assert (fresh[110:, :] == 0).all()
    np.testing.assert_array_equal(fresh[:90, :120], dst[:90, :120])


def test_positional_and_keyword_arguments_of_cv2(image):
    H = scaling(1.5, 0.5, 0.5)
    a = mipwarp.warpPerspective(image, H, (90, 70), None, cv2.INTER_CUBIC, cv2.BORDER_REPLICATE, 0)
    b = mipwarp.warpPerspective(src=image, M=H, dsize=(90, 70), dst=None, flags=cv2.INTER_CUBIC,
                                borderMode=cv2.BORDER_REPLICATE, borderValue=0)
    np.testing.assert_array_equal(a, b)


def test_matrix_and_size_of_any_numeric_kind(image):
    reference = mipwarp.warpPerspective(image, translation(2.0, 1.0), (64, 48))
    for M in ([[1, 0, 2], [0, 1, 1], [0, 0, 1]], translation(2, 1).astype(np.float32),
              translation(2, 1).astype(np.int64), np.asfortranarray(translation(2, 1))):
        np.testing.assert_array_equal(mipwarp.warpPerspective(image, M, (64, 48)), reference)
    np.testing.assert_array_equal(
        mipwarp.warpPerspective(image, translation(2, 1), [np.int64(64), np.int32(48)],
                                flags=np.int64(cv2.INTER_LINEAR)), reference)
