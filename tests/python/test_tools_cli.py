"""The tools' command lines as a pip user meets them: --help with an example
and every default, --version, and one line naming the extra to install when a
tool's optional dependency is missing."""

import argparse
import subprocess
import sys

import numpy as np
import pytest

import mipwarp
from mipwarp.tools import batch, plane, rectify

PARSERS = {"mipwarp-rectify": rectify.parser, "mipwarp-plane": plane.parser, "mipwarp-batch": batch.parser}
MODULES = {"mipwarp-rectify": "rectify", "mipwarp-plane": "plane", "mipwarp-batch": "batch"}


def run_tool(prog, argv, before="pass"):
    """Runs the tool as its console script does, in a fresh interpreter, after the statements `before`."""
    code = f"import sys; {before}; from mipwarp.tools.{MODULES[prog]} import main; sys.exit(main({argv!r}))"
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("prog", PARSERS)
def test_help_shows_every_default_and_an_example_that_parses(prog):
    p = PARSERS[prog]()
    text = p.format_help()
    flat = " ".join(text.split())
    for action in p._actions:
        if action.option_strings and action.default not in (None, False, argparse.SUPPRESS):
            assert f"default {action.default}" in flat, action.dest
    example = text.split("example:")[1].split()
    assert example[0] == prog
    p.parse_args(example[1:])  # exits on a bad argument


@pytest.mark.parametrize("prog", PARSERS)
def test_version_names_the_tool_and_the_package_version(prog):
    r = run_tool(prog, ["--version"])
    assert r.returncode == 0 and r.stdout == f"{prog} {mipwarp.__version__}\n", r.stderr


@pytest.mark.parametrize("prog, module, extra, argv", [
    ("mipwarp-rectify", "OpenImageIO", "tools", ["--help"]),
    ("mipwarp-plane", "cv2", "tools", ["--help"]),
    ("mipwarp-batch", "tqdm", "tools", ["--help"]),
    ("mipwarp-batch", "distributed", "dask",
     ["in.png", "--homography", "1,0,0,0,1,0,0,0,1", "--outdir", "{d}", "--scheduler", "tcp://127.0.0.1:1", "--quiet"]),
])
def test_a_missing_optional_dependency_is_one_line_naming_the_extra(tmp_path, prog, module, extra, argv):
    # None in sys.modules makes `import module` raise ModuleNotFoundError, as when it is not installed.
    r = run_tool(prog, [a.format(d=tmp_path) for a in argv], before=f"sys.modules[{module!r}] = None")
    assert r.returncode == 1
    assert r.stderr.count("\n") == 1 and f"pip install 'mipwarp[{extra}]'" in r.stderr, r.stderr


def test_the_plane_example_shows_a_plane(tmp_path):
    # A checker of 16-texel squares: where the plane is seen, the panel's lower
    # rows alternate; a camera so far that every footprint covers many squares
    # (the example once had --height 40) renders them a flat mean grey.
    from mipwarp.tools import _io
    checker = ((np.indices((128, 128)).sum(axis=0) // 16 % 2) * 255).astype(np.uint8)
    _io.write_image(str(tmp_path / "texture.png"), np.repeat(checker[..., None], 3, axis=2))
    example = plane.parser().format_help().split("example:")[1].split()[1:]
    argv = [str(tmp_path / a) if a.endswith(".png") else a for a in example]
    assert plane.main(argv) == 0
    image, _ = _io.read_image(str(tmp_path / "plane.png"))
    width = int(example[example.index("--size") + 1].split("x")[0])
    gaussian = image[image.shape[0] // 2:, :width].astype(float)
    assert gaussian.std() > 40, gaussian.std()  # a checker's grey levels spread: 0 to 255, std 127
