"""mipwarp.remap: cv2.remap's argument order and map formats, and footprint filtering."""

import cv2
import numpy as np
import pytest

import mipwarp
from helpers import random_image

FILTERS = [mipwarp.FILTER_GAUSSIAN, mipwarp.FILTER_TRILINEAR, mipwarp.FILTER_EWA]


def grid(h, w, scale=1.0, offset=0.0):
    """The float32 maps x' = scale x + offset, y' = scale y + offset."""
    y, x = np.mgrid[0:h, 0:w].astype(np.float32)
    return scale * x + offset, scale * y + offset


def smooth_image(h, w):
    y, x = np.mgrid[0:h, 0:w]
    return (0.5 + 0.4 * np.sin(0.11 * x) * np.cos(0.07 * y)).astype(np.float32)


@pytest.mark.parametrize("filter", FILTERS)
def test_identity_maps_of_every_format_return_the_input(filter):
    src = random_image((30, 41, 3), np.uint8)
    mapx, mapy = grid(30, 41)
    points = np.dstack([mapx, mapy])
    fixed1, fixed2 = cv2.convertMaps(mapx, mapy, cv2.CV_16SC2)
    for map1, map2 in [(mapx, mapy), (points, None), (fixed1, fixed2), (fixed1, None)]:
        out = mipwarp.remap(src, map1, map2, mipwarp.INTER_LINEAR, filter=filter)
        np.testing.assert_array_equal(out, src)


def test_magnification_matches_cv2_remap():
    # Below a texel per pixel mipwarp interpolates, as cv2.remap does; cv2
    # rounds the map to 1/32 of a pixel, which moves this image (slope below
    # 0.05 per pixel) by less than 0.05 / 64.
    src = smooth_image(40, 50)
    mapx, mapy = grid(60, 80, scale=0.5, offset=3.0)
    for interpolation in [cv2.INTER_LINEAR, cv2.INTER_CUBIC]:
        ours = mipwarp.remap(src, mapx, mapy, interpolation, borderMode=cv2.BORDER_REFLECT)
        theirs = cv2.remap(src, mapx, mapy, interpolation, borderMode=cv2.BORDER_REFLECT)
        np.testing.assert_allclose(ours, theirs, atol=1e-3)


@pytest.mark.parametrize("filter", FILTERS)
def test_minification_is_filtered(filter):
    # A 4x shrink of noise: the exact answer is the mean of each 4x4 block
    # (cv2.resize INTER_AREA); cv2.remap samples one point of it.
    src = random_image((128, 128), np.float32)
    mapx, mapy = grid(32, 32, scale=4.0, offset=1.5)
    area = cv2.resize(src, (32, 32), interpolation=cv2.INTER_AREA)
    ours = mipwarp.remap(src, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT, filter=filter)
    theirs = cv2.remap(src, mapx, mapy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)
    assert np.abs(ours - area).mean() < 0.5 * np.abs(theirs - area).mean()


def test_fisheye_maps_in_both_formats_agree():
    K = np.array([[160.0, 0, 127.5], [0, 160.0, 127.5], [0, 0, 1]])
    D = np.array([0.05, -0.01, 0.0, 0.0])
    P = np.array([[40.0, 0, 49.5], [0, 40.0, 39.5], [0, 0, 1]])
    src = random_image((256, 256), np.uint8)
    mapx, mapy = cv2.fisheye.initUndistortRectifyMap(K, D, np.eye(3), P, (100, 80), cv2.CV_32FC1)
    fixed1, fixed2 = cv2.fisheye.initUndistortRectifyMap(K, D, np.eye(3), P, (100, 80), cv2.CV_16SC2)
    a = mipwarp.remap(src, mapx, mapy, cv2.INTER_LINEAR).astype(float)
    b = mipwarp.remap(src, fixed1, fixed2, cv2.INTER_LINEAR).astype(float)
    assert a.shape == (80, 100)
    # 1/32-pixel rounding of the map: a fraction of a grey level on average.
    assert np.abs(a - b).mean() < 1.0


def test_dst_mipmap_and_keywords():
    src = smooth_image(64, 64)
    mapx, mapy = grid(16, 16, scale=3.0, offset=2.0)
    expected = mipwarp.remap(src, mapx, mapy, cv2.INTER_LINEAR, None, cv2.BORDER_CONSTANT, 0.5, texels=64)
    dst = np.zeros((16, 16), np.float32)
    returned = mipwarp.remap(src, mapx, mapy, cv2.INTER_LINEAR, dst, cv2.BORDER_CONSTANT, 0.5, texels=64)
    assert returned is dst
    np.testing.assert_array_equal(dst, expected)
    pyramid = mipwarp.Mipmap(src)
    np.testing.assert_array_equal(
        mipwarp.remap(pyramid, mapx, mapy, cv2.INTER_LINEAR, borderValue=0.5, texels=64), expected)


def test_seams_and_invalid_entries_give_finite_output():
    src = smooth_image(50, 50)
    mapx, mapy = grid(40, 40, scale=2.5)
    mapx = np.mod(mapx, 50.0)  # seams where x wraps
    mapx[10:15, 5:20] = -1e6   # invalid entries
    mapy[20, 30] = np.nan
    for border in [cv2.BORDER_CONSTANT, cv2.BORDER_WRAP, cv2.BORDER_REPLICATE]:
        out = mipwarp.remap(src, mapx, mapy, cv2.INTER_CUBIC, borderMode=border, borderValue=0.25)
        assert np.isfinite(out).all()
    out = mipwarp.remap(src, mapx, mapy, cv2.INTER_LINEAR, borderValue=0.25)
    assert np.all(out[10:15, 5:20] == np.float32(0.25))


def test_bad_arguments_raise():
    src = np.zeros((20, 20), np.uint8)
    mapx, mapy = grid(10, 10)
    with pytest.raises(TypeError, match="map1 must be of dtype"):
        mipwarp.remap(src, mapx.astype(np.float64), mapy, cv2.INTER_LINEAR)
    with pytest.raises(TypeError, match="map2 must be a numpy array"):
        mipwarp.remap(src, mapx, "map", cv2.INTER_LINEAR)
    with pytest.raises(ValueError, match="map1 must be shaped"):
        mipwarp.remap(src, np.zeros((10, 10, 3), np.float32), None, cv2.INTER_LINEAR)
    with pytest.raises(ValueError, match="map2"):
        mipwarp.remap(src, mapx, mapy[:5], cv2.INTER_LINEAR)
    with pytest.raises(ValueError, match="unsupported maps"):
        mipwarp.remap(src, mapx, None, cv2.INTER_LINEAR)
    with pytest.raises(TypeError, match="interpolation"):
        mipwarp.remap(src, mapx, mapy, "linear")
    with pytest.raises(ValueError, match="interpolation"):
        mipwarp.remap(src, mapx, mapy, cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)
    with pytest.raises(TypeError, match="unexpected keyword"):
        mipwarp.remap(src, mapx, mapy, cv2.INTER_LINEAR, texles=8)
    points = np.zeros((10, 10, 2), np.float32)
    with pytest.raises(ValueError, match="share memory"):
        mipwarp.remap(np.zeros((20, 20, 2), np.float32), points, None, cv2.INTER_LINEAR, points)
