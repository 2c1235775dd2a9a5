"""The rectified page's shape: its aspect ratio recovered from the four
corners as a camera of square pixels, its principal point at the photo's
centre, images a rectangle (Zhang and He's whiteboard scanning), so that the
default size and --size Wx0 / 0xH keep the page's proportions; the mean of
opposite edges where the corners admit no camera. Checked on exact projections
of known rectangles, on the demo's letter page, and against the C++ twin when
it is built."""

import math
import os
import re
import subprocess

import numpy as np
import pytest

from helpers import CPP_RECTIFY, cpp_twin_runs
from mipwarp.tools import _common, _io, rectify

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def rotation(rx, ry, rz):
    """Rotations about x, then y, then z, in degrees."""
    def about(axis, deg):
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        i, j = [k for k in range(3) if k != axis]
        r = np.eye(3)
        r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
        return r
    return about(2, rz) @ about(1, ry) @ about(0, rx)


def photographed(width, height, photo, f, angles, distance):
    """The corners, clockwise from top-left, of a width x height rectangle centred
    `distance` ahead of a pinhole camera of focal length f (pixels), square
    pixels, principal point at the centre of a `photo` = (w, h) image."""
    K = np.array([[f, 0, (photo[0] - 1) / 2], [0, f, (photo[1] - 1) / 2], [0, 0, 1]])
    R = rotation(*angles)
    local = np.array([[-width / 2, -height / 2, 0], [width / 2, -height / 2, 0], [width / 2, height / 2, 0],
                      [-width / 2, height / 2, 0]])
    p = (K @ (R @ local.T + np.array([[0], [0], [distance]]))).T
    return p[:, :2] / p[:, 2:]


@pytest.mark.parametrize("width, height", [(850, 1100), (2000, 1000), (500, 500), (297, 210)])
@pytest.mark.parametrize("f, angles", [(1200, (-30, 10, 5)), (800, (25, -35, -10)), (3000, (10, 40, 0)),
                                       (700, (-50, 15, 20))])
def test_the_ratio_of_a_photographed_rectangle_is_recovered(width, height, f, angles):
    photo = (1600, 1200)
    c = photographed(width, height, photo, f, angles, 2.5 * max(width, height))
    assert _common.page_aspect(c, photo) == pytest.approx(width / height, rel=1e-9)


def test_a_keystone_leaves_the_focal_length_unfixed_and_a_normal_lens_is_assumed():
    # Tilted about the horizontal alone: top and bottom stay parallel in the photo, their vanishing point at
    # infinity, so any focal length fits the corners; a normal lens (one photo diagonal) is assumed.
    photo = (1600, 1200)
    for f, width, height in [(2000, 850, 1100), (2000, 1000, 500)]:
        c = photographed(width, height, photo, f, (-35, 0, 0), 2.5 * max(width, height))
        assert c[0, 1] == pytest.approx(c[1, 1]) and c[2, 1] == pytest.approx(c[3, 1])
        assert _common.page_aspect(c, photo) == pytest.approx(width / height, rel=1e-9)


def test_a_parallelogram_takes_the_mean_of_opposite_edges():
    # An affine image: no vanishing point, no focal length; opposite edges are equal, their ratio the page's.
    c = np.array([[10.0, 10.0], [210.0, 50.0], [250.0, 150.0], [50.0, 110.0]])
    assert _common.page_aspect(c, (400, 300)) == pytest.approx(math.hypot(200, 40) / math.hypot(40, 100), rel=1e-12)


def test_corners_that_admit_no_camera_take_the_mean_of_opposite_edges():
    # A quad wider at the top, seen with the principal point far below it: its edges' vanishing directions
    # would need an imaginary focal length (f^2 < 0).
    c = np.array([[0.0, 0.0], [100.0, 10.0], [70.0, 50.0], [30.0, 45.0]])
    edges = [math.hypot(*(c[(k + 1) % 4] - c[k])) for k in range(4)]  # top, right, bottom, left
    assert _common.page_aspect(c, (101, 2001)) == pytest.approx((edges[0] + edges[2]) / (edges[1] + edges[3]),
                                                                rel=1e-12)


def demo_corners():
    """The corners of samples/demo.sh's photographed letter page (ImageMagick's, less 0.5) and its photo's size."""
    script = open(os.path.join(ROOT, "samples", "demo.sh")).read()
    corners = re.search(r"corners_im=\(([^)]*)\)", script)[1].replace(" ", ",")
    photo = tuple(int(v) for v in re.search(r"viewport=(\d+)x(\d+)", script).groups())
    return _common.parse_corners(corners) - 0.5, photo


def test_the_demos_letter_page_comes_out_letter_shaped():
    c, photo = demo_corners()
    assert _common.page_aspect(c, photo) == pytest.approx(850 / 1100, rel=0.01)
    w, h = _common.rectified_size(c, photo)
    assert w / h == pytest.approx(850 / 1100, rel=0.01)
    assert _common.rectified_size(c, photo, (283, 0))[1] == pytest.approx(283 * 1100 / 850, abs=2)


@pytest.mark.parametrize("size", [None, "283x0", "0x400"])
def test_both_twins_give_the_page_its_shape(tmp_path, size, capsys):
    c, photo = demo_corners()
    source = str(tmp_path / "photo.png")
    _io.write_image(source, np.zeros((photo[1], photo[0], 1), np.uint8))
    corners = ",".join(f"{v:g}" for v in c.ravel())
    args = ["--corners", corners, "--filter", "trilinear"] + (["--size", size] if size else [])
    assert rectify.main([source, str(tmp_path / "py.png")] + args) == 0
    want = _common.rectified_size(c, photo, _common.parse_size(size) if size else (0, 0))
    assert f"output  {tmp_path / 'py.png'}: {want[0]}x{want[1]}," in capsys.readouterr().out
    assert want[0] / want[1] == pytest.approx(850 / 1100, rel=0.01)
    if not cpp_twin_runs():
        pytest.skip("the C++ twin is not built in build/, or does not start here")
    r = subprocess.run([CPP_RECTIFY, source, str(tmp_path / "cpp.png")] + args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert f"output  {tmp_path / 'cpp.png'}: {want[0]}x{want[1]}," in r.stdout
