"""The installed package: typed, documented, importable beside cv2 in either order."""

import ast
import pathlib
import subprocess
import sys

import pytest

import mipwarp

API = ["warpPerspective", "warpAffine", "Mipmap", "setNumThreads", "getNumThreads"]


def test_stub_and_marker_are_installed():
    root = pathlib.Path(mipwarp.__file__).parent
    assert (root / "py.typed").is_file()
    stub = ast.parse((root / "_mipwarp.pyi").read_text())
    defined = {node.name: node for node in stub.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    assert set(API) <= set(defined)
    keyword_only = [a.arg for a in defined["warpPerspective"].args.kwonlyargs]
    assert {"filter", "texels", "alpha", "lod"} <= set(keyword_only)
    positional = [a.arg for a in defined["warpPerspective"].args.args]
    assert positional == ["src", "M", "dsize", "dst", "flags", "borderMode", "borderValue"]


def test_every_function_has_a_docstring():
    for name in API:
        assert len(getattr(mipwarp, name).__doc__ or "") > 40, name
    for member in ("__init__", "level", "levels"):
        assert getattr(mipwarp.Mipmap, member).__doc__, member
    assert "texels" in mipwarp.warpPerspective.__doc__


@pytest.mark.parametrize("order", ["import cv2, mipwarp", "import mipwarp, cv2"])
def test_imports_beside_cv2(order):
    script = order + "; import numpy as np; img = np.ones((8, 8, 3), np.uint8); " \
        "assert (mipwarp.warpPerspective(img, np.eye(3), (8, 8)) == cv2.warpPerspective(img, np.eye(3), (8, 8))).all()"
    subprocess.run([sys.executable, "-c", script], check=True, timeout=60)
