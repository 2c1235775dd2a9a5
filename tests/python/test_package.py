"""The installed package: typed, documented, importable beside cv2 in either order."""

import ast
import pathlib
import subprocess
import sys

import pytest

import mipwarp

API = ["warpPerspective", "warpAffine", "remap", "Mipmap", "setNumThreads", "getNumThreads",
       "toLinearLight", "fromLinearLight", "linearLightValue",  # linearLight's decode and encode
       "FootprintFilter", "LevelOfDetail"]  # the last two: the filter= and lod= constants' enums
MIPMAP_API = ["__init__", "fromLevels", "level", "levels"]
# Every warp: its positional arguments, cv2's names in cv2's order.
POSITIONAL = {"warpPerspective": ["src", "M", "dsize", "dst", "flags", "borderMode", "borderValue"],
              "warpAffine": ["src", "M", "dsize", "dst", "flags", "borderMode", "borderValue"],
              "remap": ["src", "map1", "map2", "interpolation", "dst", "borderMode", "borderValue"]}


def test_the_api_lists_are_whole():
    # A name added to the module or to Mipmap and left out of these lists fails here.
    compiled = mipwarp._mipwarp  # whose names `import mipwarp` exports
    assert {n for n in dir(compiled) if not n.startswith("_") and not isinstance(getattr(compiled, n), int)} == set(API)
    assert {n for n in vars(mipwarp.Mipmap) if not n.startswith("_")} | {"__init__"} == set(MIPMAP_API)


def test_stub_and_marker_are_installed():
    root = pathlib.Path(mipwarp.__file__).parent
    assert (root / "py.typed").is_file()
    stub = ast.parse((root / "_mipwarp.pyi").read_text())
    defined = {node.name: node for node in stub.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    assert set(API) <= set(defined)
    methods = {node.name for node in defined["Mipmap"].body if isinstance(node, ast.FunctionDef)}
    assert set(MIPMAP_API) <= methods
    for name, positional in POSITIONAL.items():
        assert [a.arg for a in defined[name].args.args] == positional, name
        keyword_only = [a.arg for a in defined[name].args.kwonlyargs]
        assert {"filter", "texels", "alpha", "lod"} <= set(keyword_only), name


def described(obj):
    """The docstring without the signature nanobind puts first (which alone would pass for one)."""
    doc = obj.__doc__ or ""
    name = getattr(obj, "__name__", "")
    return doc.partition("\n\n")[2] if name and doc.startswith(name + "(") else doc


def test_every_function_has_a_docstring():
    for name in API:
        assert len(described(getattr(mipwarp, name))) > 40, name
    for member in MIPMAP_API:
        assert len(described(getattr(mipwarp.Mipmap, member))) > 20, member
    for name in POSITIONAL:
        assert "texels read per output pixel" in described(getattr(mipwarp, name)), name


@pytest.mark.parametrize("order", ["import cv2, mipwarp", "import mipwarp, cv2"])
def test_imports_beside_cv2(order):
    script = order + "; import numpy as np; img = np.ones((8, 8, 3), np.uint8); " \
        "assert (mipwarp.warpPerspective(img, np.eye(3), (8, 8)) == cv2.warpPerspective(img, np.eye(3), (8, 8))).all()"
    subprocess.run([sys.executable, "-c", script], check=True, timeout=60)
