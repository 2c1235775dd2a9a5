"""Images with alpha in the tools: colour filtered premultiplied and divided
back (as the C++ twins do, bit for bit), so an identity warp returns its
input and a half-transparent edge keeps the colour of its visible side."""

import subprocess

import numpy as np
import OpenImageIO as oiio
import pytest

from helpers import CPP_RECTIFY, cpp_twin_runs
from mipwarp.tools import _common, batch, plane, rectify

MIPWARP_FILTERS = ["gaussian", "trilinear", "ewa"]


def rgba(h, w, dtype, seed=0):
    """Random colour under random alpha, with alpha 0 (a column) and opaque (a row) among it."""
    top = np.iinfo(dtype).max if np.issubdtype(dtype, np.integer) else 1.0
    rng = np.random.default_rng(seed)
    image = rng.integers(0, int(top) + 1, (h, w, 4)) if top != 1.0 else rng.random((h, w, 4))
    image[5, :, 3], image[:, 3, 3] = top, 0
    return image.astype(dtype)


def write_raw(path, image, fmt=None):
    """Writes the values as a file stores them (colour unassociated in a PNG): OpenImageIO, told so."""
    spec = oiio.ImageSpec(image.shape[1], image.shape[0], image.shape[2], fmt or str(image.dtype))
    spec.attribute("oiio:UnassociatedAlpha", 1)
    out = oiio.ImageOutput.create(path)
    assert out.open(path, spec) and out.write_image(image) and out.close(), out.geterror()


def read_raw(path):
    """The values as the file stores them, and its format: OpenImageIO, told not to premultiply."""
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    inp = oiio.ImageInput.open(path, config)
    spec = inp.spec()
    pixels = inp.read_image(0, 0, 0, spec.nchannels, {"uint8": "uint8", "uint16": "uint16"}.get(str(spec.format),
                                                                                                 "float"))
    inp.close()
    return pixels, str(spec.format)


def identity_corners(w, h):
    return f"-0.5,-0.5,{w - 0.5},-0.5,{w - 0.5},{h - 0.5},-0.5,{h - 0.5}"


@pytest.mark.parametrize("name, dtype, fmt", [("in.png", np.uint8, "uint8"), ("in16.png", np.uint16, "uint16"),
                                              ("in.tif", np.uint8, "uint8")])
@pytest.mark.parametrize("filter", MIPWARP_FILTERS + ["linear"])
def test_an_identity_rectify_returns_every_visible_pixel_bit_for_bit(tmp_path, name, dtype, fmt, filter):
    image = rgba(24, 32, dtype)
    src, out = str(tmp_path / name), str(tmp_path / ("out_" + name))
    write_raw(src, image, fmt)
    assert rectify.main([src, out, "--corners", identity_corners(32, 24), "--size", "32x24", "--filter", filter]) == 0
    got, got_fmt = read_raw(out)
    assert got_fmt == fmt and got.dtype == dtype
    visible = image[..., 3] > 0
    assert np.array_equal(got[..., 3], image[..., 3])
    assert np.array_equal(got[visible], image[visible])
    # Premultiplied, the colour under alpha 0 is 0: what OpenImageIO's unpremult and ImageMagick leave.
    assert (got[~visible] == 0).all() and (~visible).sum() >= 24


def test_an_identity_rectify_of_a_premultiplied_exr_returns_it_as_it_is(tmp_path):
    # OpenEXR stores colour premultiplied: the tools filter it as it is, and write it so.
    image = rgba(24, 32, np.float32)
    image[..., :3] *= image[..., 3:]
    src, out = str(tmp_path / "in.exr"), str(tmp_path / "out.exr")
    write_raw(src, image, "float")
    assert rectify.main([src, out, "--corners", identity_corners(32, 24), "--size", "32x24"]) == 0
    assert np.array_equal(read_raw(out)[0], image)


def half_transparent_edge(path, dtype):
    """Opaque red on the left, and on the right alpha 0 over bright green: colour no one sees."""
    top = np.iinfo(dtype).max
    image = np.zeros((32, 40, 4), dtype)
    image[:, :20] = (top, 0, 0, top)
    image[:, 20:] = (0, top, 0, 0)
    write_raw(path, image)
    return top


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
@pytest.mark.parametrize("filter", MIPWARP_FILTERS + ["linear"])
def test_a_half_transparent_edge_keeps_the_colour_of_its_visible_side(tmp_path, dtype, filter):
    src, out = str(tmp_path / "edge.png"), str(tmp_path / "out.png")
    top = half_transparent_edge(src, dtype)
    # Rotated and shrunk 1.5 times: the output pixels along the edge mix visible and invisible texels.
    assert rectify.main([src, out, "--corners", "3,1,39,5,35,31,1,27", "--size", "26x20", "--filter", filter]) == 0
    got, _ = read_raw(out)
    alpha = got[..., 3]
    assert ((alpha > 0) & (alpha < top)).sum() >= 5  # the edge, half transparent
    assert (got[alpha > 0][:, :3] == (top, 0, 0)).all()  # red, not a red-green mix
    # Where alpha is 0: black, or red where the filtered alpha was above 0 but rounds to 0.
    assert (got[alpha == 0][:, 1:] == 0).all()


def test_batch_filters_alpha_as_rectify_does(tmp_path, capsys):
    src = str(tmp_path / "edge.png")
    half_transparent_edge(src, np.uint8)
    out = tmp_path / "out"
    out.mkdir()
    M = _common.rectify_homography(_common.parse_corners("3,1,39,5,35,31,1,27"), (13, 10))
    assert batch.main([src, "--homography", ",".join(f"{v:.17g}" for v in M.ravel()), "--size", "13x10", "--outdir",
                       str(out), "--jobs", "1", "--quiet"]) == 0
    assert rectify.main([src, str(tmp_path / "rectified.png"), "--corners", "3,1,39,5,35,31,1,27",
                         "--size", "13x10"]) == 0
    assert np.array_equal(read_raw(str(out / "edge.png"))[0], read_raw(str(tmp_path / "rectified.png"))[0])


def test_an_exr_output_keeps_colour_premultiplied(tmp_path):
    image = rgba(24, 32, np.uint8)
    src, out = str(tmp_path / "in.png"), str(tmp_path / "out.exr")
    write_raw(src, image)
    assert rectify.main([src, out, "--corners", identity_corners(32, 24), "--size", "32x24"]) == 0
    got, fmt = read_raw(out)
    assert fmt == "half"  # the input's uint8 in OpenEXR's nearest, scaled to [0, 1]
    a = image[..., 3:] / 255.0
    assert np.abs(got[..., :3] - np.rint(image[..., :3] * a) / 255.0).max() <= 1e-3
    assert np.abs(got[..., 3:] - a).max() <= 1e-3


def test_a_jpeg_output_holds_colour_over_black_and_says_so(tmp_path, capsys):
    # JPEG holds no alpha (the read-back found 3 channels where 4 were written, and the tool failed).
    src, out = str(tmp_path / "in.png"), str(tmp_path / "out.jpg")
    write_raw(src, np.full((24, 32, 4), (200, 100, 50, 128), np.uint8))
    # Over black in codes, c 128 / 255 rounded; in linear light (the default
    # for a PNG), the light of c times 128 / 255, encoded (JPEG's own YCbCr
    # round trip moves that colour by a code).
    for flag, colour, tolerance in [(["--no-linear-light"], (100, 50, 25), 0), ([], (147, 72, 34), 1)]:
        assert rectify.main([src, out, "--corners", "1,0,30,1,29,20,1,21", "--border", "replicate",
                             "--overwrite"] + flag) == 0
        assert "out.jpg: 31x21, uint8, without alpha (the file format cannot hold it: colour over black)\n" in \
            capsys.readouterr().out
        got, _ = read_raw(out)
        assert got.shape == (21, 31, 3) and np.abs(got.astype(int) - colour).max() <= tolerance, flag


def test_the_plane_labels_are_opaque_on_a_grey_and_alpha_texture(tmp_path):
    # The labels' shadow was drawn (0, 0, 0, max): on grey and alpha, (0, 0), a transparent hole.
    src, out = str(tmp_path / "ga.png"), str(tmp_path / "all.png")
    texture = np.full((32, 32, 2), 255, np.uint8)
    texture[..., 0] = (np.indices((32, 32)).sum(axis=0) // 4 % 2) * 255
    write_raw(src, texture)
    assert plane.main([src, out, "--size", "160x100", "--filter", "all"]) == 0
    got, _ = read_raw(out)
    assert got.shape == (100, 640, 2) and (got[..., 1] == 255).all()


@pytest.mark.skipif(not cpp_twin_runs(), reason="the C++ tools are not built in build/, or do not start here")
@pytest.mark.parametrize("dtype, fmt", [(np.uint8, "uint8"), (np.uint16, "uint16")])
@pytest.mark.parametrize("filter", MIPWARP_FILTERS)
def test_the_twins_write_the_same_pixels_for_an_image_with_alpha(tmp_path, dtype, fmt, filter):
    src = str(tmp_path / "in.png")
    write_raw(src, rgba(32, 40, dtype, seed=3), fmt)
    args = ["--corners", "3,1,39,5,35,31,1,27", "--size", "17x13", "--filter", filter,
            "--border", "constant", "--border-value", "10,20,200,100"]
    assert rectify.main([src, str(tmp_path / "py.png")] + args) == 0
    r = subprocess.run([CPP_RECTIFY, src, str(tmp_path / "cpp.png")] + args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    py, cpp = read_raw(str(tmp_path / "py.png"))[0], read_raw(str(tmp_path / "cpp.png"))[0]
    assert np.array_equal(py, cpp)
    assert (py[..., 3] < np.iinfo(dtype).max).any() and (py[..., 3] > 0).any()
