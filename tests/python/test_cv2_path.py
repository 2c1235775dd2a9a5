"""Where no footprint is filtered (INTER_NEAREST, or every footprint at most a
texel in the types whose interpolation OpenCV computes as mipwarp promises)
the Python call is the caller's cv2 call itself: cv2's pixels to the bit, its
IPP kernels included, and its dst rules; and the magnified part of a call
that shrinks elsewhere is cv2's warp of that part. MIPWARP_CV2=0 keeps
mipwarp's own build of the warp, which agrees with cv2 within its 1/32-texel
grid."""

import os
import subprocess
import sys

import cv2
import numpy as np
import pytest

import mipwarp
from helpers import random_image

SIZE = (48, 40)  # (width, height)


def turn(degrees, scale):
    return cv2.getRotationMatrix2D(((SIZE[0] - 1) / 2, (SIZE[1] - 1) / 2), degrees, scale)


# 2x3 for warpAffine, 3x3 for warpPerspective: a turn at 1:1, a 2x magnification, a mild perspective.
MATRICES = {
    "turn": turn(33, 1.0),
    "magnify": turn(-20, 2.0),
    "perspective": np.array([[1.6, 0.1, 3], [-0.05, 1.5, 2], [0.002, 0.001, 1]]),
}
FLAGS = [cv2.INTER_NEAREST, cv2.INTER_LINEAR, cv2.INTER_CUBIC, cv2.INTER_LANCZOS4]


def warp(module, src, M, flags, **kw):
    function = module.warpAffine if M.shape[0] == 2 else module.warpPerspective
    return function(src, M, SIZE, flags=flags, borderMode=cv2.BORDER_REFLECT_101, **kw)


@pytest.mark.parametrize("matrix", MATRICES)
@pytest.mark.parametrize("flags", FLAGS)
@pytest.mark.parametrize("dtype,channels", [(np.uint8, 3), (np.uint8, 1), (np.uint16, 4), (np.int16, 2)])
def test_unfiltered_call_is_cv2s_to_the_bit(matrix, flags, dtype, channels):
    src = random_image((SIZE[1], SIZE[0], channels), np.uint16 if dtype == np.int16 else dtype, seed=4)
    src = src.astype(dtype)
    ours, theirs = warp(mipwarp, src, MATRICES[matrix], flags), warp(cv2, src, MATRICES[matrix], flags)
    assert ours.dtype == theirs.dtype and ours.shape == theirs.shape
    assert np.array_equal(ours, theirs)


def test_dst_is_filled_in_place_as_cv2_fills_it():
    src = random_image((SIZE[1], SIZE[0], 3), np.uint8, seed=5)
    dst = np.zeros((SIZE[1], SIZE[0], 3), np.uint8)
    out = warp(mipwarp, src, MATRICES["turn"], cv2.INTER_LINEAR, dst=dst)
    assert out is dst
    assert np.array_equal(dst, warp(cv2, src, MATRICES["turn"], cv2.INTER_LINEAR))


def test_filtered_call_is_not_cv2s():
    # A 3x shrink aliases in cv2; mipwarp's filtered pixels differ from it.
    src = random_image((SIZE[1] * 3, SIZE[0] * 3), np.uint8, seed=6)
    M = np.diag([1 / 3, 1 / 3, 1.0])
    assert not np.array_equal(warp(mipwarp, src, M, cv2.INTER_LINEAR), warp(cv2, src, M, cv2.INTER_LINEAR))


def test_float_rotation_keeps_a_constant_exactly():
    # Floats stay on mipwarp's own path: cv2's cubic kernel moves a constant by an ulp.
    src = np.full((SIZE[1], SIZE[0]), 0.7, np.float32)
    out = warp(mipwarp, src, MATRICES["turn"], cv2.INTER_CUBIC)
    assert np.all(out == np.float32(0.7))


def test_without_cv2_the_own_build_agrees_within_the_grid():
    # MIPWARP_CV2=0: the library's own OpenCV warp; its 8-bit linear and cv2's
    # differ only where cv2 5.1's float kernels skip the 1/32-texel grid.
    script = (
        "import cv2, numpy as np, mipwarp\n"
        "src = np.add.outer(np.arange(40.0), np.arange(48.0)).astype(np.uint8)\n"
        "M = cv2.getRotationMatrix2D((23.5, 19.5), 33, 1.0)\n"
        "a = mipwarp.warpAffine(src, M, (48, 40), flags=cv2.INTER_LINEAR)\n"
        "b = cv2.warpAffine(src, M, (48, 40), flags=cv2.INTER_LINEAR)\n"
        "print(int(np.abs(a.astype(int) - b).max()))\n"
    )
    env = dict(os.environ, MIPWARP_CV2="0")
    result = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    assert int(result.stdout) <= 1


@pytest.mark.parametrize("flags", FLAGS[1:])
def test_magnified_pixels_of_a_partly_shrinking_call_are_cv2s(flags):
    # A ground plane: the destination's top row takes the source's 96 columns,
    # its bottom row 25 (footprints from 7.4 texels down to 0.13). The
    # magnified pixels are cv2's warp of their rectangle: cv2 5.1's float-point
    # interpolation, where the linked OpenCV 4.6 rounds points to 1/32 texel
    # (6 levels off cv2 on noise). The rectangle's own origin moves cv2's
    # float arithmetic by an ulp, so a pixel may round the other way.
    src = random_image((96, 96, 3), np.uint8, seed=8)
    dsize = (80, 60)
    src_quad = np.float32([[0, 0], [95, 0], [60, 95], [35, 95]])
    dst_quad = np.float32([[0, 0], [79, 0], [79, 59], [0, 59]])
    to_source = cv2.getPerspectiveTransform(dst_quad, src_quad)
    flags |= cv2.WARP_INVERSE_MAP
    ours = mipwarp.warpPerspective(src, to_source, dsize, flags=flags, borderMode=cv2.BORDER_REFLECT_101)
    theirs = cv2.warpPerspective(src, to_source, dsize, flags=flags, borderMode=cv2.BORDER_REFLECT_101)
    y, x = np.mgrid[0 : dsize[1], 0 : dsize[0]]
    w = to_source[2, 0] * x + to_source[2, 1] * y + to_source[2, 2]
    magnified = abs(np.linalg.det(to_source)) / w**3 < 0.99
    assert magnified.sum() > 2000 and (~magnified).sum() > 1000
    diff = np.abs(ours.astype(int) - theirs)[magnified]
    assert diff.max() <= 1 and np.mean(diff == 0) > 0.99


def test_a_client_that_puts_mipwarp_in_cv2s_place_gets_cv2s_pixels():
    # albumentations under tests/clients: cv2.warpAffine is mipwarp's; the
    # call that mipwarp hands to cv2 goes to cv2's own compiled function.
    script = (
        "import cv2, numpy as np, mipwarp\n"
        "native = cv2.warpAffine\n"
        "cv2.warpAffine = mipwarp.warpAffine\n"
        "src = np.add.outer(np.arange(40.0), np.arange(48.0)).astype(np.uint8)\n"
        "M = cv2.getRotationMatrix2D((23.5, 19.5), 33, 1.0)\n"
        "print(np.array_equal(cv2.warpAffine(src, M, (48, 40)), native(src, M, (48, 40))))\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True, timeout=60)
    assert result.stdout.strip() == "True"


def test_the_hand_over_band_meets_cv2s_own_pixels():
    # Just past a footprint of one texel the default filter blends into its
    # bilinear partner, which is the interpolation of the caller's cv2 (5.x in
    # float, 4.x on its 1/32 grid): the band's pixels are cv2's to a level, as
    # the magnified pixels beside them are cv2's own (issue 29's seam).
    src = random_image((256, 256, 3), np.uint8, seed=29)
    inside = (slice(48, 208), slice(48, 208))  # footprints inside the source
    for degrees in (0, 17, 45):
        M = cv2.getRotationMatrix2D((127.5, 127.5), degrees, 1 - 1e-5)
        ours = mipwarp.warpAffine(src, M, (256, 256)).astype(int)
        theirs = cv2.warpAffine(src, M, (256, 256)).astype(int)
        assert np.abs(ours[inside] - theirs[inside]).max() <= 1, degrees
