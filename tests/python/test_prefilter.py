"""FILTER_PREFILTER, the cheap filter, from Python: the core blurs the level
the call's footprint picks (WarpPlan::PATH_PREFILTER) and the caller's cv2
warps it, so that the result is cv2's own warp of a Gaussian-prefiltered
source, sigma^2 = 0.3 (m^2 - 1)^0.35 (tests/test_prefilter.cpp holds the
plan's facts)."""

import math

import cv2
import numpy as np
import pytest

import mipwarp
from helpers import random_image

PREFILTER = dict(filter=mipwarp.FILTER_PREFILTER)


def rotation(size, degrees, scale):
    return cv2.getRotationMatrix2D(((size - 1) / 2, (size - 1) / 2), degrees, scale)


@pytest.mark.parametrize("border", [cv2.BORDER_CONSTANT, cv2.BORDER_REPLICATE, cv2.BORDER_REFLECT_101])
@pytest.mark.parametrize("scale", [0.5, 0.7, 0.9])
def test_a_shrink_is_cv2s_warp_of_the_blurred_source(border, scale):
    # m = 1 / scale source texels per destination pixel along both axes:
    # level 0, sigma^2 = 0.3 (m^2 - 1)^0.35, the border extended by 3 sigma.
    src = random_image((96, 96, 3), np.uint8, seed=30)
    M = rotation(96, 17, scale)
    sigma = math.sqrt(0.3 * (1 / scale ** 2 - 1) ** 0.35)
    r = math.ceil(3 * sigma)
    extended = cv2.copyMakeBorder(src, r, r, r, r, border, value=(9, 99, 199))
    blurred = cv2.GaussianBlur(extended, (2 * r + 1, 2 * r + 1), sigma, sigmaY=sigma)[r:-r, r:-r]
    theirs = cv2.warpAffine(blurred, M, (96, 96), borderMode=border, borderValue=(9, 99, 199))
    ours = mipwarp.warpAffine(src, M, (96, 96), borderMode=border, borderValue=(9, 99, 199), **PREFILTER)
    assert ours.shape == theirs.shape and ours.dtype == theirs.dtype
    assert np.abs(ours.astype(int) - theirs).max() <= 1


def test_a_5x_shrink_is_cv2s_warp_of_pyramid_level_1_blurred():
    # m = 5: level 1's texels span the footprint 2.5 times, the rest a blur.
    src = random_image((160, 160, 3), np.uint8, seed=31)
    M = rotation(160, 17, 0.2)
    to_source = np.linalg.inv(np.vstack([M, [0, 0, 1]]))
    to_level = np.array([[0.5, 0, -0.25], [0, 0.5, -0.25], [0, 0, 1]]) @ to_source
    level = np.ascontiguousarray(mipwarp.Mipmap(src).level(1))
    sigma = math.sqrt(0.3 * (2.5 ** 2 - 1) ** 0.35)
    r = math.ceil(3 * sigma)
    extended = cv2.copyMakeBorder(level, r, r, r, r, cv2.BORDER_REFLECT_101)
    blurred = cv2.GaussianBlur(extended, (2 * r + 1, 2 * r + 1), sigma, sigmaY=sigma)[r:-r, r:-r]
    theirs = cv2.warpAffine(blurred, to_level[:2], (160, 160), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                            borderMode=cv2.BORDER_REFLECT_101)
    ours = mipwarp.warpAffine(src, M, (160, 160), borderMode=cv2.BORDER_REFLECT_101, **PREFILTER)
    assert np.abs(ours.astype(int) - theirs).max() <= 1


def test_a_magnification_is_cv2s_warp_to_the_bit_and_dst_is_written():
    src = random_image((64, 64, 3), np.uint8, seed=3)
    M = rotation(64, 20, 1.4)
    dst = np.zeros_like(src)
    out = mipwarp.warpAffine(src, M, (64, 64), dst=dst, **PREFILTER)
    assert out is dst
    np.testing.assert_array_equal(dst, cv2.warpAffine(src, M, (64, 64)))


def test_a_grating_at_nyquist_is_blurred_to_its_mean():
    # The checkerboard's frequency (1/2, 1/2) at a 2x shrink: OpenCV's sampled
    # Gaussian of sigma^2 = 0.44 passes 0.05 of it there (tests/test_prefilter.cpp
    # derives the bound); cv2's bilinear aliases it.
    y, x = np.mgrid[0:128, 0:128]
    src = np.where((x + y) % 2, 255, 0).astype(np.uint8)
    M = rotation(128, 10, 0.5)
    ours = mipwarp.warpAffine(src, M, (128, 128), borderMode=cv2.BORDER_WRAP, **PREFILTER)
    assert abs(ours.mean() - 127.5) < 1 and np.abs(ours - 127.5).max() < 7.5
    assert cv2.warpAffine(src, M, (128, 128), borderMode=cv2.BORDER_WRAP).std() > 20


def test_remap_refuses_it_saying_why():
    src = np.zeros((8, 8), np.uint8)
    mx, my = np.meshgrid(np.arange(8, dtype=np.float32), np.arange(8, dtype=np.float32))
    with pytest.raises(ValueError, match="remap's footprints vary"):
        mipwarp.remap(src, mx, my, cv2.INTER_LINEAR, **PREFILTER)
