"""linearLight=True: the source averaged as light, as GPUs filter sRGB
textures (issue 31's analytic facts), and the part cv2 warps in linear light too."""

import numpy as np
import pytest

import mipwarp
from helpers import random_image, scaling

FILTERS = [mipwarp.FILTER_GAUSSIAN, mipwarp.FILTER_TRILINEAR, mipwarp.FILTER_EWA, mipwarp.FILTER_PREFILTER]
SHRINK4 = scaling(0.25, -0.375, -0.375)  # destination x covers source [4x, 4x + 4), as cv2.resize


def checker(n, channels):
    """One-texel black and white squares, (n, n, channels) uint8."""
    y, x = np.mgrid[0:n, 0:n]
    return np.repeat((((x + y) % 2) * 255).astype(np.uint8)[..., None], channels, axis=2)


def encode(linear):
    """IEC 61966-2-1's encode of linear values in [0, 1], to a share of the maximum code."""
    linear = np.asarray(linear, dtype=np.float64)
    return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)


@pytest.mark.parametrize("filter", FILTERS)
@pytest.mark.parametrize("channels", [1, 3, 4])
def test_checker_shrunk_four_times_is_half_the_light(filter, channels):
    src = checker(64, channels)
    if channels == 4:
        src[..., 3] = 255
    light = mipwarp.warpPerspective(src, SHRINK4, (16, 16), borderMode=mipwarp.BORDER_WRAP, filter=filter,
                                    linearLight=True)
    codes = mipwarp.warpPerspective(src, SHRINK4, (16, 16), borderMode=mipwarp.BORDER_WRAP, filter=filter)
    colour = slice(0, min(channels, 3))
    light, codes = light.reshape(16, 16, -1), codes.reshape(16, 16, -1)
    assert np.abs(light[..., colour].astype(int) - 188).max() <= 1
    assert np.abs(codes[..., colour].astype(int) - 128).max() <= 1
    if channels == 4:
        assert (light[..., 3] == 255).all()


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
@pytest.mark.parametrize("channels", [1, 3, 4])
def test_every_code_round_trips(dtype, channels):
    n = np.iinfo(dtype).max + 1
    codes = np.repeat(np.arange(n, dtype=dtype).reshape(1, n, 1), channels, axis=2)
    if channels == 4:
        codes[..., 3] = np.iinfo(dtype).max // 3
    linear = mipwarp.toLinearLight(codes)
    assert linear.dtype == (np.uint16 if dtype == np.uint8 and channels != 4 else np.float32)
    np.testing.assert_array_equal(mipwarp.fromLinearLight(linear, dtype), codes)


def test_encode_is_the_nearest_code_of_the_standard():
    linear = np.arange(65536, dtype=np.uint16).reshape(1, -1)
    encoded = mipwarp.fromLinearLight(linear, np.uint8)
    np.testing.assert_array_equal(encoded.ravel(), np.round(255 * encode(linear.ravel() / 65535.0)))


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
@pytest.mark.parametrize("filter", FILTERS)
def test_constant_image_stays_exactly_constant(dtype, filter):
    value = np.array([77, 140, 201, 180]) * (1 if dtype == np.uint8 else 257)
    src = np.broadcast_to(value.astype(dtype), (128, 128, 4)).copy()
    H = np.array([[0.6, 0.3, 5.0], [0.02, 0.4, 8.0], [0.001, 0.002, 1.0]])
    out = mipwarp.warpPerspective(src, H, (96, 64), borderMode=mipwarp.BORDER_REFLECT_101, filter=filter,
                                  linearLight=True)
    assert (out == value.astype(dtype)).all()


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
@pytest.mark.parametrize("shape", [(23, 37), (23, 37, 3), (23, 37, 4)])
def test_identity_returns_the_source_bit_for_bit(dtype, shape):
    src = random_image(shape, dtype, seed=31)
    if len(shape) == 3 and shape[2] == 4:
        src[..., 3] = np.maximum(src[..., 3], 1)  # alpha 0 clears the colour under it
    out = mipwarp.warpPerspective(src, np.eye(3), None, linearLight=True)
    assert out.dtype == src.dtype and out.shape == src.shape
    np.testing.assert_array_equal(out, src)


@pytest.mark.parametrize("filter", FILTERS[:3])
def test_alpha_zero_gives_colour_zero(filter):
    src = np.zeros((64, 64, 4), np.uint8)
    src[...] = (0, 255, 0, 0)  # green under alpha 0
    src[16:48, 16:48] = (0, 0, 255, 255)
    out = mipwarp.warpPerspective(src, scaling(1 / 3, -1 / 3, -1 / 3), (21, 21),
                                  borderMode=mipwarp.BORDER_REPLICATE, filter=filter, linearLight=True)
    assert (out[..., 1] == 0).all()
    clear = out[..., 3] == 0
    assert clear.any() and (out[clear] == 0).all()
    assert (out[~clear][..., 2] == 255).all()


def test_cv2_part_is_warped_in_linear_light():
    # A magnified half (cv2's warp of the linear image) and a minified half
    # (the filter) of one call: the magnified pixels are those of the same
    # warp of the decoded image, encoded, bit for bit.
    src = random_image((64, 64, 3), np.uint8, seed=7)
    H = np.array([[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.012, 0.0, 1.0]])
    out = mipwarp.warpPerspective(src, H, (96, 64), linearLight=True)
    linear = mipwarp.warpPerspective(mipwarp.toLinearLight(src), H, (96, 64))
    np.testing.assert_array_equal(out, mipwarp.fromLinearLight(linear, np.uint8))
    plain = mipwarp.warpPerspective(src, H, (96, 64))
    assert (out != plain).any()


def test_dst_mipmap_remap_and_border_value():
    src = checker(64, 3)
    dst = np.zeros((16, 16, 3), np.uint8)
    assert mipwarp.warpPerspective(src, SHRINK4, (16, 16), dst, borderMode=mipwarp.BORDER_WRAP,
                                   linearLight=True) is dst
    np.testing.assert_array_equal(
        mipwarp.warpPerspective(mipwarp.Mipmap(src), SHRINK4, (16, 16), borderMode=mipwarp.BORDER_WRAP,
                                linearLight=True), dst)
    y, x = np.mgrid[0:16, 0:16].astype(np.float32)
    remapped = mipwarp.remap(src, 4 * x + 1.5, 4 * y + 1.5, mipwarp.INTER_LINEAR, borderMode=mipwarp.BORDER_WRAP,
                             linearLight=True)
    assert np.abs(remapped.astype(int) - 188).max() <= 1
    bordered = mipwarp.warpPerspective(src, SHRINK4, (32, 32), borderValue=(10, 128, 250), linearLight=True)
    assert tuple(bordered[31, 31]) == (10, 128, 250)


def test_transparent_border_leaves_dst():
    src = random_image((32, 32, 3), np.uint8, seed=5)
    dst = random_image((48, 48, 3), np.uint8, seed=6)
    before = dst.copy()
    mipwarp.warpPerspective(src, scaling(0.5, -0.25, -0.25), (48, 48), dst, borderMode=mipwarp.BORDER_TRANSPARENT,
                            linearLight=True)
    np.testing.assert_array_equal(dst[:, 16:], before[:, 16:])
    assert (dst[:16, :16] != before[:16, :16]).any()


def test_default_is_cv2s_encoded_values_and_floats_are_refused():
    assert mipwarp.warpPerspective.__doc__.count("linearLight") >= 1
    src = checker(64, 3)
    np.testing.assert_array_equal(mipwarp.warpPerspective(src, SHRINK4, (16, 16)),
                                  mipwarp.warpPerspective(src, SHRINK4, (16, 16), linearLight=False))
    with pytest.raises(TypeError, match="linearLight"):
        mipwarp.warpPerspective(np.zeros((8, 8, 3), np.float32), SHRINK4, (4, 4), linearLight=True)
    with pytest.raises(TypeError, match="linearLight must be of type bool"):
        mipwarp.warpPerspective(src, SHRINK4, (16, 16), linearLight="yes")


def test_patch_cv2_passes_it_on():
    import cv2
    src = checker(64, 3)
    with mipwarp.patch_cv2(linearLight=True):
        inside = cv2.warpPerspective(src, SHRINK4, (16, 16), borderMode=cv2.BORDER_WRAP)
    assert np.abs(inside.astype(int) - 188).max() <= 1
