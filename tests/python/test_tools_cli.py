"""The tools' command lines as a pip user meets them: --help with an example
and every default, --version, and one line naming the extra to install when a
tool's optional dependency is missing."""

import argparse
import subprocess
import sys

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
