"""The tools' --linear-light and --no-linear-light, and their default: linear
light for 8- and 16-bit files whose metadata says sRGB or names no colour
space, as stored for float files (samples' Rectify.FiltersSRGBCodesInLinearLightByDefault)."""

import numpy as np
import pytest

pytest.importorskip("OpenImageIO")

from mipwarp.tools import _io, batch, rectify  # noqa: E402

CORNERS = ["--corners", "-0.5,-0.5,63.5,-0.5,63.5,63.5,-0.5,63.5"]


def checker():
    y, x = np.mgrid[0:64, 0:64]
    return np.repeat((((x + y) % 2) * 255).astype(np.uint8)[..., None], 3, axis=2)


@pytest.mark.parametrize("name, flag, grey, says", [
    ("in.png", [], 188, "light   linear light (the file says "),
    ("in.tif", [], 188, "light   linear light (no colour space in the file: sRGB assumed)"),
    ("in.png", ["--no-linear-light"], 128, "light   sRGB codes averaged as they are"),
    ("in.png", ["--linear-light"], 188, "light   linear light (--linear-light)"),
])
def test_a_checker_shrunk_four_times(tmp_path, capsys, name, flag, grey, says):
    src, out = str(tmp_path / name), str(tmp_path / "out.png")
    _io.write_image(src, checker())
    assert rectify.main([src, out, *CORNERS, "--size", "16x16", "--border", "wrap"] + flag) == 0
    assert says in capsys.readouterr().out
    got, _ = _io.read_image(out)
    assert np.abs(got.astype(int) - grey).max() <= 1


def test_a_float_file_is_linear_already(tmp_path, capsys):
    src, out = str(tmp_path / "in.exr"), str(tmp_path / "out.exr")
    _io.write_image(src, checker().astype(np.float32) / 255, "float")
    assert rectify.main([src, out, *CORNERS]) == 0
    assert "light   as stored: its pixels are floats, linear light already" in capsys.readouterr().out
    assert rectify.main([src, out, *CORNERS, "--overwrite", "--linear-light"]) == 1
    assert "--linear-light decodes sRGB codes" in capsys.readouterr().err


def test_batch_takes_the_flag(tmp_path, capsys):
    src = str(tmp_path / "in.png")
    _io.write_image(src, checker())
    H = "0.25,0,-0.375,0,0.25,-0.375,0,0,1"
    for flag, grey in [([], 188), (["--no-linear-light"], 128)]:
        out = tmp_path / f"out{grey}"
        out.mkdir()
        assert batch.main([src, "--homography", H, "--size", "16x16", "--border", "wrap", "--outdir", str(out),
                           "--jobs", "1"] + flag) == 0, capsys.readouterr().err
        got, _ = _io.read_image(str(out / "in.png"))
        assert np.abs(got.astype(int) - grey).max() <= 1, flag
