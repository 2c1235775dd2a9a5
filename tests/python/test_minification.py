"""Where cv2 aliases: a checkerboard on a receding plane, minified several
times over, more at its far edge. The reference is the exact area average of each output pixel's
footprint, computed by supersampling 16x16 per pixel."""

import cv2
import numpy as np
import pytest

import mipwarp

SIZE = 512
DSIZE = (128, 64)


def scene():
    y, x = np.mgrid[0:SIZE, 0:SIZE]
    checkerboard = ((x // 4 + y // 4) % 2).astype(np.float32)  # 4-pixel squares
    corners = np.float32([[0, 0], [SIZE - 1, 0], [SIZE - 1, SIZE - 1], [0, SIZE - 1]])
    trapezoid = np.float32([[36, 4], [92, 4], [124, 60], [4, 60]])
    return checkerboard, cv2.getPerspectiveTransform(corners, trapezoid)


def supersampled(src, H, k=16):
    # Sample (u, v) of the k-times finer grid has its centre at
    # ((u + 0.5) / k - 0.5, (v + 0.5) / k - 0.5) in output pixels.
    fine = np.array([[k, 0, (k - 1) / 2], [0, k, (k - 1) / 2], [0, 0, 1]]) @ H
    samples = cv2.warpPerspective(src, fine, (DSIZE[0] * k, DSIZE[1] * k), flags=cv2.INTER_LINEAR)
    return samples.reshape(DSIZE[1], k, DSIZE[0], k).mean(axis=(1, 3))


def rms_error(out, reference, inside):
    return float(np.sqrt(np.mean((out - reference)[inside] ** 2)))


@pytest.mark.parametrize("keywords", [{}, {"filter": mipwarp.FILTER_TRILINEAR}, {"filter": mipwarp.FILTER_EWA}],
                         ids=["gaussian", "trilinear", "ewa"])
def test_closer_to_the_area_average_than_cv2(keywords):
    src, H = scene()
    reference = supersampled(src, H)
    # Pixels whose footprint lies inside the plane, away from its edges.
    plane = cv2.warpPerspective(np.ones_like(src), H, DSIZE, flags=cv2.INTER_NEAREST)
    inside = cv2.erode(plane, np.ones((5, 5), np.uint8)) > 0
    assert inside.sum() > 4000

    ours = rms_error(mipwarp.warpPerspective(src, H, DSIZE, **keywords), reference, inside)
    theirs = rms_error(cv2.warpPerspective(src, H, DSIZE, flags=cv2.INTER_LINEAR), reference, inside)
    # Measured: cv2 0.38; Gaussian 0.075, trilinear 0.037, EWA 0.077.
    assert theirs > 0.3
    assert ours < 0.3 * theirs


def test_smooth_mode_keeps_a_constant_and_a_ramp():
    """FILTER_EWA weighs one level symmetrically about the pixel's centre and
    normalises: a constant stays exactly constant, and on a 4x shrink, where
    the centre lies on the level's grid, a ramp stays the ramp, sampled."""
    constant = np.full((96, 128, 3), 77, np.uint8)
    rotate = cv2.getRotationMatrix2D((64, 48), 30, 0.3)
    out = mipwarp.warpAffine(constant, rotate, (40, 30), borderMode=cv2.BORDER_REPLICATE, filter=mipwarp.FILTER_EWA)
    assert np.array_equal(out, np.full_like(out, 77))

    y, x = np.mgrid[0:256, 0:256]
    ramp = (0.001 * x + 0.0023 * y + 0.1).astype(np.float32)
    shrink = np.float64([[0.25, 0, -0.375], [0, 0.25, -0.375], [0, 0, 1]])
    out = mipwarp.warpPerspective(ramp, shrink, (64, 64), borderMode=cv2.BORDER_REFLECT, filter=mipwarp.FILTER_EWA)
    yy, xx = np.mgrid[0:64, 0:64]
    expected = 0.001 * (4 * xx + 1.5) + 0.0023 * (4 * yy + 1.5) + 0.1
    inner = (slice(9, -9), slice(9, -9))  # away from the border, which the ellipse reaches
    assert np.abs(out[inner] - expected[inner]).max() < 2e-6
