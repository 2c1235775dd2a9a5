"""cv2's antialiasing recipes of the quality harness (bench/quality/methods.py)
put their pixels where the matrix says: on a linear ramp, which bilinear
interpolation, pyrDown's symmetric kernel and INTER_AREA's box all keep
linear, each recipe's interior equals the ramp at the mapped pixel centre."""

import os
import sys
from types import SimpleNamespace

import cv2
import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench", "quality"))
import methods  # noqa: E402

SLOPE = (0.01, 0.003)  # per source pixel in x and y; the offsets tested are a tenth of a pixel or more


def ramp(width, height):
    ys, xs = np.mgrid[0:height, 0:width].astype(np.float64)
    return (0.1 + SLOPE[0] * xs + SLOPE[1] * ys).astype(np.float32)


def expected(M, dsize):
    """The ramp at each destination pixel centre mapped back through M."""
    w, h = dsize
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
    H = np.linalg.inv(M)
    c = H[2, 0] * xs + H[2, 1] * ys + H[2, 2]
    u = (H[0, 0] * xs + H[0, 1] * ys + H[0, 2]) / c
    v = (H[1, 0] * xs + H[1, 1] * ys + H[1, 2]) / c
    return 0.1 + SLOPE[0] * u + SLOPE[1] * v


@pytest.mark.parametrize("k", [2, 4, 8])
def test_supersampling_centres_the_large_image_on_each_destination_pixel(k):
    # A 2x shrink: every sample of the k x k block lands inside the source.
    M = np.array([[0.5, 0, -0.25], [0, 0.5, -0.25], [0, 0, 1.0]])
    scene = SimpleNamespace(texture=ramp(96, 64), M=M, dsize=(48, 32), border=cv2.BORDER_REPLICATE)
    out = methods.supersample(k)(scene)
    inner = (slice(1, -1), slice(1, -1))
    # cv2's INTER_LINEAR rounds coordinates to 1/32 pixel; the block's offsets are multiples of it.
    np.testing.assert_allclose(out[inner], expected(M, scene.dsize)[inner], rtol=0, atol=2e-5)


def test_pyramid_recipe_warps_from_the_level_of_the_median_scale():
    # A 4x shrink about pixel centres: two pyrDowns, then a 1:1 warp of level 2.
    M = np.array([[0.25, 0, -0.375], [0, 0.25, -0.375], [0, 0, 1.0]])
    scene = SimpleNamespace(texture=ramp(256, 192), M=M, dsize=(64, 48), border=cv2.BORDER_REPLICATE)
    out = methods.pyramid_linear(scene)
    # pyrDown's border breaks the ramp within a few pixels of the edge, on each level.
    inner = (slice(3, -3), slice(3, -3))
    np.testing.assert_allclose(out[inner], expected(M, scene.dsize)[inner], rtol=0, atol=2e-5)


@pytest.mark.parametrize("angle, scale", [(0.0, 0.25), (30.0, 1 / 3), (-75.0, 2.0)])
def test_median_scale_of_a_similarity_is_its_inverse_scale(angle, scale):
    A = cv2.getRotationMatrix2D((100.0, 80.0), angle, scale)
    M = np.vstack([A, [0, 0, 1]])
    assert methods.median_scale(M, (200, 160)) == pytest.approx(1 / scale, rel=1e-12)


@pytest.mark.parametrize("scale, levels", [(1.0, 0), (2.5, 0), (0.5, 1), (1 / 3, 1), (0.25, 2), (0.2, 2), (0.125, 3)])
@pytest.mark.parametrize("angle", [0.0, 30.0])
def test_pyramid_level_is_the_coarsest_where_the_median_pixel_covers_a_texel(scale, levels, angle):
    # About a pixel centre, as the harness's scenes: M's inverse is then not exact in binary.
    M = np.vstack([cv2.getRotationMatrix2D((31.5, 23.5), angle, scale), [0, 0, 1]])
    assert methods.pyramid_levels(M, (64, 48)) == levels
