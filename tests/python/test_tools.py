"""mipwarp-rectify and mipwarp-plane on small files of every kind, checked
against the library called directly."""

import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import mipwarp
from mipwarp.tools import _common, _io, plane, rectify

CORNERS = "6.5,4,40,9,37.5,30,3,26"


def pattern(h, w, c, dtype):
    """A smooth pattern with detail, channel c offset, spanning the dtype (floats in [0, 1])."""
    y, x, k = np.mgrid[0:h, 0:w, 0:c]
    v = 0.5 + 0.4 * np.sin(0.3 * x + 0.7 * k) * np.cos(0.23 * y - 0.5 * k)
    top = np.iinfo(dtype).max if np.issubdtype(dtype, np.integer) else 1.0
    return (v * top).round().astype(dtype) if top != 1.0 else v.astype(dtype)


def expected_rectified(path, output, corners=CORNERS, **options):
    """The tool's result for `path` into `output`, from the library: the pyramid built from the file's pixels."""
    source = _common.read_source(path)
    c = _common.parse_corners(corners)
    size = _common.rectified_size(c, (source.level0.shape[1], source.level0.shape[0]))
    return _common.stored(_common.warp(source, _common.rectify_homography(c, size), size, **options), source, output)


def source8(pyramid, level0):
    """A Source of a pyramid of 8-bit pixels without alpha."""
    return _common.Source(pyramid, level0, "uint8", np.dtype(np.uint8))


@pytest.mark.parametrize("name, channels, dtype, fmt, tolerance", [
    ("page.png", 3, np.uint8, "uint8", 0),
    ("page16.tif", 1, np.uint16, "uint16", 0),
    ("page.exr", 3, np.float32, "half", 1e-3),
    # Filtered premultiplied, divided back for the file (stored).
    ("rgba.png", 4, np.uint8, "uint8", 0),
])
def test_rectify_keeps_type_channels_and_format(tmp_path, capsys, name, channels, dtype, fmt, tolerance):
    src, out = str(tmp_path / name), str(tmp_path / ("out_" + name))
    _io.write_image(src, pattern(34, 44, channels, dtype), fmt)
    assert rectify.main([src, out, "--corners", CORNERS]) == 0
    assert "homography" in capsys.readouterr().out
    got, got_fmt = _io.read_image(out)
    want = expected_rectified(src, out)
    assert got_fmt == fmt
    assert got.dtype == dtype and got.shape == (22, 35, channels)  # the longer edges: 34.7 and 22.3 pixels
    assert np.abs(got.astype(np.float64) - want).max() <= tolerance


def test_rectify_options_reach_the_warp(tmp_path):
    src, out = str(tmp_path / "in.png"), str(tmp_path / "out.tif")
    _io.write_image(src, pattern(34, 44, 3, np.uint8))
    corners = tmp_path / "corners.json"
    corners.write_text(json.dumps({"corners": [[6.5, 4], [40, 9], [37.5, 30], [3, 26]]}))
    assert rectify.main([src, out, "--corners", str(corners), "--size", "30x0", "--filter", "ewa",
                         "--border", "replicate", "--depth", "float"]) == 0
    got, fmt = _io.read_image(out)
    assert fmt == "float" and got.shape == (19, 30, 3)
    c = _common.parse_corners(CORNERS)
    source = _common.read_source(src)
    want = _common.stored(_common.warp(source, _common.rectify_homography(c, (30, 19)), (30, 19),
                                       filter="ewa", border="replicate"), source, out)
    assert np.abs(got - want / 255.0).max() <= 1e-6  # uint8 written as float is scaled to [0, 1]


@pytest.fixture
def custom_tx(tmp_path):
    """A .tx made by maketx whose levels 1 to 6 are given (--mipimage), each a
    constant far from the mean of the level below, so that a warp that reads
    them differs from one on a pyramid rebuilt from level 0. Returns its path
    and its levels."""
    if not shutil.which("maketx"):
        pytest.skip("no maketx")
    levels = [pattern(32, 64, 3, np.uint8)] + [np.full((32 >> k or 1, 64 >> k, 3), 30 * k, np.uint8)
                                               for k in range(1, 7)]
    names = [str(tmp_path / f"level{k}.tif") for k in range(7)]
    for name, level in zip(names, levels):
        _io.write_image(name, level)
    tx = str(tmp_path / "custom.tx")
    subprocess.run(["maketx", names[0], "-o", tx] + [a for n in names[1:] for a in ("--mipimage", n)],
                   check=True, capture_output=True)
    return tx, levels


def test_rectify_reads_the_levels_of_a_tx(tmp_path, capsys, custom_tx):
    tx, levels = custom_tx
    read, _, _ = _io.read_levels(tx)
    assert len(read) == 7 and all(np.array_equal(a, b) for a, b in zip(read, levels))
    out = str(tmp_path / "out.png")
    corners, size = "2,1,60,3,55,30,1,25", (7, 4)  # an 8x shrink: 64 texels a pixel, read on level 1 or 2
    assert rectify.main([tx, out, "--corners", corners, "--size", "7x4"]) == 0
    assert "7 MIP levels" in capsys.readouterr().out
    got, _ = _io.read_image(out)
    M = _common.rectify_homography(_common.parse_corners(corners), size)
    assert np.array_equal(got, _common.warp(source8(mipwarp.Mipmap.fromLevels(levels), levels[0]), M, size))
    rebuilt = _common.warp(source8(mipwarp.Mipmap(levels[0]), levels[0]), M, size)
    assert np.abs(got.astype(int) - rebuilt).max() > 50  # the given levels are 30..90, the rebuilt ones about 128


def test_plane_reads_the_levels_of_a_tx(tmp_path, capsys, custom_tx):
    tx, levels = custom_tx
    out = str(tmp_path / "out.png")
    camera = ["--size", "80x50", "--height", "0.3", "--pitch", "15", "--yaw", "10"]
    assert plane.main([tx, out, "--no-linear-light"] + camera) == 0  # the levels' codes as maketx was given them
    assert "7 MIP levels" in capsys.readouterr().out
    got, _ = _io.read_image(out)
    M = plane.groundPlaneHomography((64, 32), (80, 50), height=0.3, pitch=15, yaw=10)
    want = _common.warp(source8(mipwarp.Mipmap.fromLevels(levels), levels[0]), M, (80, 50), border="wrap")
    assert np.array_equal(got, want)
    rebuilt = _common.warp(source8(mipwarp.Mipmap(levels[0]), levels[0]), M, (80, 50), border="wrap")
    assert np.abs(got.astype(int) - rebuilt).max() > 50


@pytest.mark.skipif(not shutil.which("maketx"), reason="no maketx")
def test_a_tx_rounding_down_is_rejected_with_the_way_out(tmp_path, capsys):
    tif, tx = str(tmp_path / "odd.tif"), str(tmp_path / "odd.tx")
    _io.write_image(tif, pattern(7, 13, 1, np.uint8))
    subprocess.run(["maketx", tif, "-o", tx], check=True, capture_output=True)
    assert rectify.main([tx, str(tmp_path / "out.png"), "--corners", "1,1,12,1,12,6,1,6"]) == 1
    err = capsys.readouterr().err
    assert "level 1 is 6x3 where mipwarp needs 7x4" in err and "maketx --resize" in err
    assert not (tmp_path / "out.png").exists()


@pytest.mark.parametrize("args, message", [
    (["{d}/missing.png", "{d}/out.png", "--corners", CORNERS], "no such file"),
    (["{d}/in.png", "{d}/out.png", "--corners", "1,2,3"], "need 8 numbers"),
    (["{d}/in.png", "{d}/out.png", "--corners", "3,26,37.5,30,40,9,6.5,4"], "clockwise"),
    (["{d}/text.png", "{d}/out.png", "--corners", CORNERS], "cannot read"),
    (["{d}/in.png", "{d}/nowhere/out.png", "--corners", CORNERS], "does not exist"),
    (["{d}/in.png", "{d}/out.unknownformat", "--corners", CORNERS], "cannot write"),
    (["{d}/in.png", "{d}/out.png", "--corners", CORNERS, "--filter", "box"], "unknown filter"),
    (["{d}/in.png", "{d}/out.png"], "--corners"),
])
def test_rectify_errors_are_one_line_with_a_failing_code_and_no_output(tmp_path, capsys, args, message):
    _io.write_image(str(tmp_path / "in.png"), pattern(34, 44, 3, np.uint8))
    (tmp_path / "text.png").write_text("not an image")
    with_exit = [a.format(d=tmp_path) for a in args]
    try:
        code = rectify.main(with_exit)
    except SystemExit as e:  # argparse's own errors
        code = e.code
    err = capsys.readouterr().err
    assert code == 1
    assert message in err and err.count("\n") == 1, err
    assert sorted(os.listdir(tmp_path)) == ["in.png", "text.png"]


@pytest.mark.parametrize("module", ["rectify", "plane", "batch"])
def test_help_runs_as_a_program(module):
    r = subprocess.run([sys.executable, "-m", f"mipwarp.tools.{module}", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "--filter" in r.stdout


@pytest.mark.parametrize("d", [0.2, 0.5 / math.tan(math.radians(25)), 3.0, 1e9])
def test_ground_plane_rows_follow_the_angle_below_the_horizon(d):
    """Ground straight ahead at horizontal distance d lands on row cy + f tan(atan(h / d) - pitch),
    in the middle column: the texture's centre on the image centre, the horizon on cy - f tan(pitch)."""
    M = plane.groundPlaneHomography((128, 96), (320, 200), height=0.5, pitch=25, yaw=40, fov=70)
    f, cx, cy, p, y = 160 / math.tan(math.radians(35)), 159.5, 99.5, math.radians(25), math.radians(40)
    ahead = 0.5 / math.tan(p)
    q = M @ [63.5 + (d - ahead) * math.sin(y) * 128, 47.5 - (d - ahead) * math.cos(y) * 128, 1]
    assert q[2] > 0  # in front of the camera
    assert np.allclose(q[:2] / q[2], [cx, cy + f * math.tan(math.atan(0.5 / d) - p)], atol=1e-6)


def test_plane_montage_holds_every_filter_as_the_library_renders_it(tmp_path):
    tex, one, allv = (str(tmp_path / n) for n in ("tex.png", "one.png", "all.exr"))
    _io.write_image(tex, pattern(32, 32, 3, np.uint8))
    camera = ["--size", "80x50", "--height", "0.3", "--pitch", "15", "--yaw", "10"]
    assert plane.main([tex, one] + camera) == 0
    source = _common.read_source(tex)
    M = plane.groundPlaneHomography((32, 32), (80, 50), height=0.3, pitch=15, yaw=10)
    assert np.array_equal(_io.read_image(one)[0],
                          _common.stored(_common.warp(source, M, (80, 50), border="wrap"), source, one))

    assert plane.main([tex, allv, "--filter", "all", "--depth", "half"] + camera) == 0
    montage, fmt = _io.read_image(allv)
    assert fmt == "half" and montage.shape == (50, 320, 3)
    for i, name in enumerate(_common.FILTERS):
        want = _common.stored(_common.warp(source, M, (80, 50), name, border="wrap"), source, allv) / 255.0
        # Below the label, the panel is the filter's own rendering.
        assert np.abs(montage[25:, 80 * i:80 * (i + 1)] - want[25:]).max() <= 1e-3, name


@pytest.mark.parametrize("name, dtype, fmt", [("tex16.tif", np.uint16, "uint16"), ("tex.exr", np.float32, "float")])
def test_plane_labels_a_montage_of_any_depth(tmp_path, name, dtype, fmt):
    # cv2 5 draws text on 8-bit images only: a 16-bit or float montage once ended in its traceback.
    tex, allv = str(tmp_path / name), str(tmp_path / ("all_" + name))
    _io.write_image(tex, pattern(32, 32, 3, dtype), fmt)
    assert plane.main([tex, allv, "--size", "80x50", "--filter", "all"]) == 0
    montage, _ = _io.read_image(allv)
    M = plane.groundPlaneHomography((32, 32), (80, 50))
    source = _common.read_source(tex)
    want = _common.stored(_common.warp(source, M, (80, 50), border="wrap"), source, allv)
    assert np.array_equal(montage[25:, :80], want[25:])  # below the label, the filter's own rendering
    white = _common.top_of(dtype)
    assert (montage[:25, :80] == white).all(axis=2).any() and (montage[:25, :80] == 0).all(axis=2).any()  # text, shadow


def test_plane_rejects_a_bad_camera(tmp_path, capsys):
    tex = str(tmp_path / "tex.png")
    _io.write_image(tex, pattern(8, 8, 1, np.uint8))
    assert plane.main([tex, str(tmp_path / "out.png"), "--fov", "200"]) == 1
    assert "field of view" in capsys.readouterr().err
    assert os.listdir(tmp_path) == ["tex.png"]
