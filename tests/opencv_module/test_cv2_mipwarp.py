"""cv2.mipwarp, mipwarp built inside OpenCV (.ci/opencv-plugin.sh), against the
nanobind package `mipwarp` of the same checkout: the same output to the bit on
the golden scenes (bench/golden.cpp: its geometries, filters, borders,
interpolations, the overloads, remap's maps, non-finite pixels), in a subset
that covers each of them, and mipwarp's own messages raised as cv2.error.

Run by .ci/opencv-plugin.sh, which puts the built cv2 first on PYTHONPATH and
names its folder in MIPWARP_CV2_DIR.
"""

import itertools
import json
import os
import pathlib
from importlib.metadata import distribution

import numpy as np
import pytest

import cv2
import mipwarp

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_cv2_is_the_build_with_mipwarp():
    built = os.environ.get("MIPWARP_CV2_DIR")
    assert built, "run through .ci/opencv-plugin.sh, which builds cv2 with mipwarp and sets MIPWARP_CV2_DIR"
    assert pathlib.Path(cv2.__file__).resolve().parent == pathlib.Path(built).resolve()
    assert cv2.__version__.startswith("4.6")
    for name in ("warpPerspective", "warpAffine", "remap", "Mipmap", "Mipmap_fromLevels", "WarpParams"):
        assert hasattr(cv2.mipwarp, name), name


def test_the_nanobind_package_is_this_checkouts():
    url = json.loads(distribution("mipwarp").read_text("direct_url.json") or "{}").get("url", "")
    assert url == ROOT.as_uri(), (f"the installed mipwarp package comes from {url or 'an index'}, not this "
                                  f"checkout: python3 -m pip install {ROOT}")


# ------------------------------------------------------------------ the golden scenes

SRC, DST = (96, 80), (64, 48)  # (width, height), as bench/golden.cpp's kSrc and kDst


def quad_to(dst, points):
    w, h = dst[0] - 0.5, dst[1] - 0.5
    corners = np.float32([[-0.5, -0.5], [w, -0.5], [w, h], [-0.5, h]])
    return cv2.getPerspectiveTransform(corners, np.float32(points)).astype(np.float64)


c, s = 3.0 * np.cos(0.4), 3.0 * np.sin(0.4)
GEOMETRIES = {  # destination to source (WARP_INVERSE_MAP)
    "plane": quad_to(DST, [[-10, 2], [105, 2], [70, 79], [20, 79]]),
    "inside": quad_to(DST, [[6, 5], [90, 8], [85, 74], [10, 70]]),
    "affine": np.array([[c, -s, 10], [s, c, -40], [0, 0, 1]]),
    "handover": np.array([[1.1, 0.02, 3.3], [-0.03, 1.12, 2.7], [0.0001, 0.0002, 1]]),
    "magnify": np.array([[0.38, 0.05, -4.2], [-0.04, 0.39, 30.5], [0.0005, -0.0003, 1]]),
    "horizon": np.array([[1, 0.2, 0], [0.1, 1, 0], [0.002, 0.03, -0.6]]),
    "huge": np.array([[40, 3, -900], [-2, 45, -700], [0, 0, 1]], np.float64),
}
FILTERS = {  # name: (filter, lod, alpha, texels)
    "gauss": (mipwarp.FILTER_GAUSSIAN, mipwarp.LOD_AREA, 0, 32),
    "gauss-a2-M8": (mipwarp.FILTER_GAUSSIAN, mipwarp.LOD_AREA, 2, 8),
    "gauss-M1": (mipwarp.FILTER_GAUSSIAN, mipwarp.LOD_AREA, 0, 1),
    "paper": (mipwarp.FILTER_GAUSSIAN, mipwarp.LOD_PAPER, 0, 32),
    "paper-a2-M128": (mipwarp.FILTER_GAUSSIAN, mipwarp.LOD_PAPER, 2, 128),
    "trilinear": (mipwarp.FILTER_TRILINEAR, mipwarp.LOD_AREA, 0, 32),
    "ewa": (mipwarp.FILTER_EWA, mipwarp.LOD_AREA, 0, 32),
}
BORDERS = {"constant": cv2.BORDER_CONSTANT, "replicate": cv2.BORDER_REPLICATE, "reflect": cv2.BORDER_REFLECT,
           "reflect101": cv2.BORDER_REFLECT_101, "wrap": cv2.BORDER_WRAP, "transparent": cv2.BORDER_TRANSPARENT,
           "isolated": cv2.BORDER_REFLECT | cv2.BORDER_ISOLATED}
INTERPOLATIONS = {"nearest": cv2.INTER_NEAREST, "linear": cv2.INTER_LINEAR, "cubic": cv2.INTER_CUBIC,
                  "lanczos": cv2.INTER_LANCZOS4, "area": cv2.INTER_AREA}
TYPES = {"8UC1": (np.uint8, 1), "8UC3": (np.uint8, 3), "16UC1": (np.uint16, 1), "16SC4": (np.int16, 4),
         "32FC1": (np.float32, 1), "32FC3": (np.float32, 3), "64FC3": (np.float64, 3), "8UC6": (np.uint8, 6)}
VALUE = (17, 200, 3000, -1)


def source(size, type_name, seed):
    """Seeded noise over the type's range, as bench/golden.cpp's source()."""
    dtype, cn = TYPES[type_name]
    noise = np.random.default_rng(seed).random((size[1], size[0], cn))
    scale, offset = {np.uint8: (255, 0), np.uint16: (65535, 0), np.int16: (60000, -30000)}.get(dtype, (1, 0))
    image = (np.round(noise * scale + offset) if np.issubdtype(dtype, np.integer) else noise).astype(dtype)
    return image[..., 0] if cn == 1 else image


def options(name):
    """The filter as the nanobind package's keywords and as cv2.mipwarp's WarpParams."""
    f, lod, alpha, texels = FILTERS[name]
    params = cv2.mipwarp.WarpParams()
    params.filter, params.lod, params.alpha, params.texels = f, lod, alpha, texels
    return dict(filter=f, lod=lod, alpha=alpha, texels=texels), params


def assert_same_bits(ours, theirs):
    assert ours.dtype == theirs.dtype and ours.shape == theirs.shape, (ours.dtype, ours.shape, theirs.dtype, theirs.shape)
    if ours.dtype.kind == "f":  # every NaN as one NaN (IEEE 754 leaves their sign and payload open)
        nan = np.isnan(ours)
        np.testing.assert_array_equal(nan, np.isnan(theirs))
        ours, theirs = np.where(nan, 0, ours), np.where(nan, 0, theirs)
    assert ours.tobytes() == theirs.tobytes(), f"{np.count_nonzero(ours != theirs)} values differ"


WARPS = [(t, f, g) for t in ("8UC1", "8UC3", "16SC4", "32FC1", "64FC3") for f in FILTERS for g in GEOMETRIES]


@pytest.mark.parametrize("type_name, filter_name, geometry", WARPS, ids=["/".join(w) for w in WARPS])
def test_perspective(type_name, filter_name, geometry):
    src = source(SRC, type_name, 1)
    kw, params = options(filter_name)
    args = (src, GEOMETRIES[geometry], DST)
    flags = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP
    ours = cv2.mipwarp.warpPerspective(*args, flags=flags, borderMode=cv2.BORDER_REFLECT_101, borderValue=VALUE,
                                       params=params)
    assert_same_bits(ours, mipwarp.warpPerspective(*args, flags=flags, borderMode=cv2.BORDER_REFLECT_101,
                                                   borderValue=VALUE, **kw))


BORDER_CASES = [(t, b, i, f, g) for t in ("8UC3", "32FC1") for b in BORDERS for i in INTERPOLATIONS
                for f in ("gauss", "ewa") for g in ("plane", "horizon")]


@pytest.mark.parametrize("type_name, border, interpolation, filter_name, geometry", BORDER_CASES,
                         ids=["/".join(c) for c in BORDER_CASES])
def test_borders(type_name, border, interpolation, filter_name, geometry):
    src = source(SRC, type_name, 2)
    kw, params = options(filter_name)
    flags = INTERPOLATIONS[interpolation] | cv2.WARP_INVERSE_MAP
    mode, H = BORDERS[border], GEOMETRIES[geometry]
    ours = source(DST, type_name, 7)  # what BORDER_TRANSPARENT leaves, filled in place
    theirs = ours.copy()
    cv2.mipwarp.warpPerspective(src, H, DST, ours, flags, mode, VALUE, params)
    mipwarp.warpPerspective(src, H, DST, theirs, flags, mode, VALUE, **kw)
    assert_same_bits(ours, theirs)


A = np.array([[0.31, 0.05, 20.5], [-0.06, 0.29, 15.2]])  # source to destination: a 3.3x shrink
HF = np.array([[0.31, 0.05, 20.5], [-0.06, 0.29, 15.2], [0.0004, 0.0011, 1]])
OVERLOADS = [(t, i, f) for t in ("8UC1", "16UC1", "32FC3", "8UC6") for i in INTERPOLATIONS for f in FILTERS]


@pytest.mark.parametrize("type_name, interpolation, filter_name", OVERLOADS, ids=["/".join(o) for o in OVERLOADS])
def test_affine_forward_and_mipmaps(type_name, interpolation, filter_name):
    src = source(SRC, type_name, 3)
    kw, params = options(filter_name)
    flags = INTERPOLATIONS[interpolation]
    assert_same_bits(cv2.mipwarp.warpAffine(src, A, DST, flags=flags, borderValue=9, params=params),
                     mipwarp.warpAffine(src, A, DST, flags=flags, borderValue=9, **kw))
    assert_same_bits(cv2.mipwarp.warpPerspective(src, HF, DST, flags=flags, borderMode=cv2.BORDER_REPLICATE,
                                                 params=params),
                     mipwarp.warpPerspective(src, HF, DST, flags=flags, borderMode=cv2.BORDER_REPLICATE, **kw))
    ours, theirs = cv2.mipwarp.Mipmap(src), mipwarp.Mipmap(src)
    assert ours.levels() == theirs.levels
    assert_same_bits(cv2.mipwarp.warpAffine(ours, A, DST, flags=flags, borderMode=cv2.BORDER_WRAP, params=params),
                     mipwarp.warpAffine(theirs, A, DST, flags=flags, borderMode=cv2.BORDER_WRAP, **kw))
    # A pyramid made elsewhere: every level a blur of the one below, not its mean.
    levels = [src]
    while levels[-1].shape[:2] != (1, 1):
        h, w = levels[-1].shape[:2]
        levels.append(cv2.resize(levels[-1], ((w + 1) // 2, (h + 1) // 2), interpolation=cv2.INTER_LINEAR))
    ours, theirs = cv2.mipwarp.Mipmap_fromLevels(levels), mipwarp.Mipmap.fromLevels(levels)
    assert_same_bits(cv2.mipwarp.warpPerspective(ours, HF, DST, flags=flags, params=params),
                     mipwarp.warpPerspective(theirs, HF, DST, flags=flags, **kw))


def maps():
    """bench/golden.cpp's remap maps: a fold and a seam, a NaN entry and a point far away; and fixed point."""
    y, x = np.mgrid[0:DST[1], 0:DST[0]].astype(np.float32)
    u, v = 1.7 * x + 0.02 * x * y - 8, 1.5 * y + 0.01 * x * x - 5
    xy = np.where((x < 40)[..., None], np.dstack([u, v]), np.dstack([200 - 2.1 * x, v + 3])).astype(np.float32)
    xy[10, 10] = (np.nan, 3)
    xy[20, 30] = (1e9, 1e9)
    fixed, index = cv2.convertMaps(xy, None, cv2.CV_16SC2)
    return {"32FC2": (xy, None), "32FC1": (np.ascontiguousarray(xy[..., 0]), np.ascontiguousarray(xy[..., 1])),
            "16SC2": (fixed, index), "16SC2-int": (fixed, None)}


REMAPS = [(t, m, i, f) for t in ("8UC3", "16SC4", "32FC1") for m in maps() for i in ("nearest", "linear", "cubic")
          for f in ("gauss", "paper", "trilinear", "ewa")]


@pytest.mark.parametrize("type_name, map_name, interpolation, filter_name", REMAPS, ids=["/".join(r) for r in REMAPS])
def test_remap(type_name, map_name, interpolation, filter_name):
    src = source(SRC, type_name, 5)
    kw, params = options(filter_name)
    map1, map2 = maps()[map_name]
    flags = INTERPOLATIONS[interpolation]
    value = (50, 60, 70, 80)
    assert_same_bits(cv2.mipwarp.remap(src, map1, map2, flags, borderValue=value, params=params),
                     mipwarp.remap(src, map1, map2, flags, borderValue=value, **kw))
    ours, theirs = source(DST, type_name, 7), source(DST, type_name, 7)
    cv2.mipwarp.remap(cv2.mipwarp.Mipmap(src), map1, map2, flags, ours, cv2.BORDER_TRANSPARENT, params=params)
    mipwarp.remap(mipwarp.Mipmap(src), map1, map2, flags, theirs, cv2.BORDER_TRANSPARENT, **kw)
    assert_same_bits(ours, theirs)


@pytest.mark.parametrize("filter_name, geometry", list(itertools.product(FILTERS, GEOMETRIES)))
def test_nonfinite(filter_name, geometry):
    """Float images holding NaN and Inf, and a NaN border value."""
    src = source(SRC, "32FC1", 8)
    for i in range(40):
        src[7 * i % SRC[1], 11 * i % SRC[0]] = (np.nan, np.inf, -np.inf)[i % 3]
    kw, params = options(filter_name)
    flags = cv2.INTER_CUBIC | cv2.WARP_INVERSE_MAP
    args = (src, GEOMETRIES[geometry], DST)
    assert_same_bits(cv2.mipwarp.warpPerspective(*args, flags=flags, borderValue=(np.nan,) * 4, params=params),
                     mipwarp.warpPerspective(*args, flags=flags, borderValue=(np.nan,) * 4, **kw))


# ------------------------------------------------------------------ the generated surface


def test_defaults_are_cv2s():
    """Every argument after dsize (remap: after interpolation) has cv2's default, and params the recommended filter."""
    src = source(SRC, "8UC3", 9)
    assert_same_bits(cv2.mipwarp.warpPerspective(src, HF, DST),
                     cv2.mipwarp.warpPerspective(src, HF, DST, None, cv2.INTER_LINEAR, cv2.BORDER_CONSTANT, 0,
                                                 cv2.mipwarp.WarpParams()))
    assert_same_bits(cv2.mipwarp.warpPerspective(src, HF, DST), mipwarp.warpPerspective(src, HF, DST))
    params = cv2.mipwarp.WarpParams()
    assert (params.filter, params.texels, params.alpha, params.lod) == (cv2.mipwarp.FILTER_GAUSSIAN, 32, 0.0,
                                                                        cv2.mipwarp.LOD_AREA)
    assert params.linearLight is False
    # In linear light too, cv2.mipwarp is the package to the bit (the C++ core decodes and encodes for both).
    params.linearLight = True
    assert_same_bits(cv2.mipwarp.warpPerspective(src, HF, DST, params=params),
                     mipwarp.warpPerspective(src, HF, DST, linearLight=True))
    for name in ("FILTER_GAUSSIAN", "FILTER_TRILINEAR", "FILTER_EWA", "LOD_PAPER", "LOD_AREA"):
        assert getattr(cv2.mipwarp, name) == getattr(mipwarp, name), name


def test_mipmap_members():
    src = source((5, 3), "16UC1", 10)
    pyr = cv2.mipwarp.Mipmap(src)
    assert (pyr.levels(), pyr.size(), pyr.type()) == (4, (5, 3), cv2.CV_16UC1)
    np.testing.assert_array_equal(pyr.level(0), src)
    assert pyr.level(3).shape == (1, 1)


@pytest.mark.parametrize("call, message", [
    (lambda src, p: cv2.mipwarp.warpPerspective(src, np.eye(3), DST, params=p(texels=0)),
     "params.texels must be in [1, 1024]"),
    (lambda src, p: cv2.mipwarp.warpPerspective(src, np.eye(3), DST, borderMode=77),
     "borderMode must be BORDER_CONSTANT"),
    (lambda src, p: cv2.mipwarp.warpAffine(src, np.eye(3), DST), "M must be 2x3"),
    (lambda src, p: cv2.mipwarp.remap(src, np.zeros((4, 4), np.int32), None, cv2.INTER_LINEAR), "unsupported maps"),
    (lambda src, p: cv2.mipwarp.Mipmap_fromLevels([src]), "Mipmap::fromLevels"),
])
def test_errors_are_cv2_errors_with_mipwarps_message(call, message):
    def params(**members):
        p = cv2.mipwarp.WarpParams()
        for k, v in members.items():
            setattr(p, k, v)
        return p
    with pytest.raises(cv2.error) as raised:
        call(source(SRC, "8UC1", 11), params)
    assert message in str(raised.value), str(raised.value)


@pytest.mark.parametrize("dtype", [np.int8, np.int32])
def test_label_maps_with_inter_nearest(dtype):
    labels = np.random.default_rng(12).integers(np.iinfo(dtype).min, np.iinfo(dtype).max, (80, 96), dtype=dtype)
    args = (labels, HF, DST)
    assert_same_bits(cv2.mipwarp.warpPerspective(*args, flags=cv2.INTER_NEAREST, borderValue=-3),
                     mipwarp.warpPerspective(*args, flags=cv2.INTER_NEAREST, borderValue=-3))
    with pytest.raises(cv2.error, match="warps only with INTER_NEAREST"):
        cv2.mipwarp.warpPerspective(*args, flags=cv2.INTER_LINEAR)
