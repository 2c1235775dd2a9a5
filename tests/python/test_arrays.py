"""Every dtype and channel layout, and every memory layout numpy can hand in."""

import numpy as np
import pytest

import mipwarp
from helpers import DTYPES, random_image, scaling, translation

SHAPES = [(24, 30), (24, 30, 1), (24, 30, 2), (24, 30, 3), (24, 30, 4)]


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("shape", SHAPES)
def test_dtype_and_layout_are_kept(dtype, shape):
    src = random_image(shape, dtype)
    out = mipwarp.warpPerspective(src, scaling(0.5), (15, 12))
    assert out.dtype == src.dtype
    assert out.shape == (12, 15) + (shape[2:] if shape[2:] != (1,) else ())  # one channel: (h, w), as in cv2
    assert out.flags.c_contiguous and out.flags.writeable
    # Each channel is warped on its own: the same as warping it alone.
    if len(shape) == 3 and shape[2] > 1:
        for c in range(shape[2]):
            alone = mipwarp.warpPerspective(np.ascontiguousarray(src[:, :, c]), scaling(0.5), (15, 12))
            np.testing.assert_array_equal(out[:, :, c], alone)


@pytest.mark.parametrize("dtype", DTYPES)
def test_constant_image_stays_constant(dtype):
    # Under any footprint, weights normalised to 1 give back a constant.
    value = 0.25 if np.issubdtype(dtype, np.floating) else np.iinfo(dtype).max // 3
    src = np.full((64, 64, 3), value, dtype)
    H = np.array([[0.3, 0.05, 2.0], [0.02, 0.25, 1.0], [0.0004, 0.0002, 1.0]])
    out = mipwarp.warpPerspective(src, H, (30, 30), borderMode=mipwarp.BORDER_REPLICATE)
    np.testing.assert_allclose(out.astype(np.float64), float(value), rtol=1e-6, atol=0)


@pytest.mark.parametrize("make_view", [
    lambda a: a[::2, 10:300],           # row step, column offset: wrapped without a copy
    lambda a: a[5:200:3, 7:250],        # odd row step
    lambda a: a[:, ::2],                # column step: copied
    lambda a: a[::-1, :],               # negative row step: copied
    lambda a: a[:, :, ::-1],            # reversed channels: copied
    lambda a: np.asfortranarray(a),     # Fortran order: copied
    lambda a: a.transpose(1, 0, 2),     # transposed: copied
], ids=["rows", "odd-rows", "columns", "reversed-rows", "reversed-channels", "fortran", "transposed"])
def test_strided_views_equal_their_copies(make_view):
    base = random_image((240, 320, 3), np.uint8)
    view = make_view(base)
    H = np.array([[0.4, 0.1, 3.0], [0.05, 0.45, 2.0], [0.0005, 0.0003, 1.0]])
    dsize = (view.shape[1] // 2, view.shape[0] // 2)
    np.testing.assert_array_equal(mipwarp.warpPerspective(view, H, dsize),
                                  mipwarp.warpPerspective(np.ascontiguousarray(view), H, dsize))


def test_single_channel_views():
    base = random_image((100, 120, 3), np.float32)
    view = base[:, :, 1]  # column step of 3 elements
    np.testing.assert_array_equal(mipwarp.warpPerspective(view, scaling(0.5), (60, 50)),
                                  mipwarp.warpPerspective(np.ascontiguousarray(view), scaling(0.5), (60, 50)))


def test_read_only_and_broadcast_inputs():
    src = random_image((50, 60, 3), np.uint16)
    expected = mipwarp.warpPerspective(src, translation(1.5, 2.5), (60, 50))
    frozen = src.copy()
    frozen.flags.writeable = False
    np.testing.assert_array_equal(mipwarp.warpPerspective(frozen, translation(1.5, 2.5), (60, 50)), expected)
    row = random_image((1, 60, 1), np.float32)
    broadcast = np.broadcast_to(row, (50, 60, 1))  # read-only, row step 0
    np.testing.assert_array_equal(mipwarp.warpPerspective(broadcast, np.eye(3), (60, 50)), broadcast[:, :, 0])


def test_source_is_not_modified():
    src = random_image((50, 60, 3), np.uint8)
    before = src.copy()
    mipwarp.warpPerspective(src, scaling(0.3), (20, 15))
    mipwarp.Mipmap(src)
    np.testing.assert_array_equal(src, before)


def test_dst_is_filled_and_returned():
    src = random_image((50, 60, 3), np.uint8)
    expected = mipwarp.warpPerspective(src, scaling(0.5), (30, 25))
    dst = np.zeros((25, 30, 3), np.uint8)
    assert mipwarp.warpPerspective(src, scaling(0.5), (30, 25), dst) is dst
    np.testing.assert_array_equal(dst, expected)
    # A window of a larger canvas: only the window is written.
    canvas = np.full((40, 50, 3), 9, np.uint8)
    window = canvas[5:30, 10:40]
    mipwarp.warpPerspective(src, scaling(0.5), (30, 25), dst=window)
    np.testing.assert_array_equal(canvas[5:30, 10:40], expected)
    assert (canvas[:5] == 9).all() and (canvas[:, :10] == 9).all() and (canvas[30:] == 9).all()
    # A single channel may come as (h, w) or (h, w, 1).
    grey = src[:, :, 0].copy()
    flat = np.zeros((25, 30), np.uint8)
    mipwarp.warpPerspective(grey, scaling(0.5), (30, 25), flat)
    np.testing.assert_array_equal(flat, mipwarp.warpPerspective(grey, scaling(0.5), (30, 25)))


def test_dst_may_be_src():
    src = random_image((50, 60, 3), np.float32)
    expected = mipwarp.warpPerspective(src, translation(3.5, -2.25), (60, 50))
    mipwarp.warpPerspective(src, translation(3.5, -2.25), (60, 50), dst=src)
    np.testing.assert_array_equal(src, expected)


def test_mipmap_levels():
    src = random_image((45, 70, 3), np.float64)
    pyramid = mipwarp.Mipmap(src)
    shapes = [pyramid.level(i).shape for i in range(pyramid.levels)]
    assert shapes == [(45, 70, 3), (23, 35, 3), (12, 18, 3), (6, 9, 3), (3, 5, 3), (2, 3, 3), (1, 2, 3),
                      (1, 1, 3)]
    np.testing.assert_array_equal(pyramid.level(0), src)
    # The top level is the mean of the image (exact weights at odd sizes).
    np.testing.assert_allclose(pyramid.level(pyramid.levels - 1)[0, 0], src.mean(axis=(0, 1)), rtol=1e-12)
    level = pyramid.level(1)
    assert level.dtype == np.float64 and not level.flags.writeable
    assert mipwarp.Mipmap(src[:, :, 0]).level(2).shape == (12, 18)


def test_mipmap_warps_like_the_array():
    src = random_image((90, 120, 4), np.uint8)
    pyramid = mipwarp.Mipmap(src)
    H = np.array([[0.3, 0.05, 2.0], [0.02, 0.25, 1.0], [0.0004, 0.0002, 1.0]])
    for keywords in ({}, {"texels": 8, "alpha": 0.5}, {"filter": mipwarp.FILTER_EWA}):
        np.testing.assert_array_equal(mipwarp.warpPerspective(pyramid, H, (40, 30), **keywords),
                                      mipwarp.warpPerspective(src, H, (40, 30), **keywords))
    A = H[:2] / H[2, 2]
    np.testing.assert_array_equal(mipwarp.warpAffine(pyramid, A, (40, 30)), mipwarp.warpAffine(src, A, (40, 30)))


def test_mipmap_keeps_its_source_alive():
    pyramid = mipwarp.Mipmap(random_image((64, 64, 3), np.uint8)[::2])  # its only reference
    level0 = pyramid.level(0)
    del pyramid  # the level's view keeps the pyramid (and the source) alive
    assert level0.shape == (32, 64, 3) and int(level0.sum()) > 0


def test_mipmap_from_levels_takes_them_as_they_are():
    # Levels 1 and up made elsewhere (here: noise, unrelated to level 0), and
    # strided, so that the binding copies them: an exact 4x shrink with the
    # trilinear filter reads level 2 texel for texel (tests/test_filters.cpp).
    src = random_image((64, 64, 3), np.float32)
    levels = [src] + [random_image((2 * (64 >> k), 64 >> k, 3), np.float32, seed=k)[::2] for k in range(1, 7)]
    pyramid = mipwarp.Mipmap.fromLevels(levels)
    assert pyramid.levels == 7
    for k in range(7):
        np.testing.assert_array_equal(pyramid.level(k), levels[k])
    shrink4 = np.array([[0.25, 0, -0.375], [0, 0.25, -0.375], [0, 0, 1]])
    del levels  # the pyramid keeps its levels alive
    out = mipwarp.warpPerspective(pyramid, shrink4, (16, 16), filter=mipwarp.FILTER_TRILINEAR,
                                  borderMode=mipwarp.BORDER_REFLECT)
    np.testing.assert_array_equal(out, pyramid.level(2))
    assert np.abs(out - mipwarp.Mipmap(src).level(2)).max() > 0.5


def test_every_filter_option_is_a_keyword():
    src = random_image((256, 256), np.float32)
    # A receding plane, minified more along y than along x.
    H = np.array([[0.172, -0.157, 20.0], [0.0, 0.0458, 5.0], [0.0, -0.00286, 1.0]])
    outputs = [mipwarp.warpPerspective(src, H, (64, 64), **keywords) for keywords in (
        {}, {"filter": mipwarp.FILTER_TRILINEAR}, {"filter": mipwarp.FILTER_EWA}, {"texels": 4},
        {"alpha": 2.0}, {"lod": mipwarp.LOD_PAPER})]
    for other in outputs[1:]:
        assert not np.array_equal(outputs[0], other)
    defaults = mipwarp.warpPerspective(src, H, (64, 64), filter=mipwarp.FILTER_GAUSSIAN, texels=32, alpha=0.0,
                                       lod=mipwarp.LOD_AREA)
    np.testing.assert_array_equal(outputs[0], defaults)
