"""The tools' command lines as a pip user meets them: --help with an example
and every default, --version, and one line naming the extra to install when a
tool's optional dependency is missing."""

import argparse
import os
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
    # The README shows the same example.
    readme = open(os.path.join(os.path.dirname(__file__), "..", "..", "README.md")).read()
    assert f"\nmipwarp-plane {' '.join(example)}\n" in readme


def test_a_value_may_start_with_a_minus_sign_or_join_its_option(tmp_path):
    h = "-1,0,31,0,1,0,0,0,1"  # a mirror: starts with a minus sign
    for argv in (["in.png", "--homography", h], ["in.png", f"--homography={h}"]):
        assert batch.parser().parse_args(argv).homography == h
    corners = "-1,0,30,1,29,20,1,21"
    for argv in (["in.png", "out.png", "--corners", corners], ["in.png", "out.png", f"--corners={corners}"]):
        assert rectify.parser().parse_args(argv).corners == corners


def test_batch_reports_every_check_that_fails_before_any_work(tmp_path, capsys):
    from mipwarp.tools import _io
    _io.write_image(str(tmp_path / "a.png"), np.zeros((4, 4, 3), np.uint8))
    jobs = [{"input": str(tmp_path / "a.png"), "output": str(tmp_path / "nowhere" / "x.png"),
             "homography": [1, 0, 0, 0, 1, 0, 0, 0, 1]},
            {"input": str(tmp_path / "a.png"), "homography": [1, 2]}]
    (tmp_path / "jobs.json").write_text(__import__("json").dumps(jobs))
    assert batch.main(["--list", str(tmp_path / "jobs.json"), "--jobs", "0", "--quiet"]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err == ["mipwarp-batch: error: --jobs 0: give at least 1 worker process",
                   f"mipwarp-batch: error: job 2 ({tmp_path / 'a.png'}): no output: give the job an 'output'",
                   f"mipwarp-batch: error: job 2 ({tmp_path / 'a.png'}): the homography needs 9 numbers, got 2"]
    # The list's other faults fixed, the missing folder is found before any work, too.
    jobs[1]["output"], jobs[1]["homography"] = str(tmp_path / "y.png"), jobs[0]["homography"]
    (tmp_path / "jobs.json").write_text(__import__("json").dumps(jobs))
    assert batch.main(["--list", str(tmp_path / "jobs.json"), "--quiet"]) == 1
    assert capsys.readouterr().err == (f"mipwarp-batch: error: cannot write '{tmp_path / 'nowhere' / 'x.png'}': "
                                       f"folder '{tmp_path / 'nowhere'}' does not exist\n")
    assert sorted(os.listdir(tmp_path)) == ["a.png", "jobs.json"]


def test_the_report_says_what_was_written_and_a_reader_that_leaves_is_no_error(tmp_path):
    from mipwarp.tools import _io
    _io.write_image(str(tmp_path / "in.png"), np.zeros((24, 32, 3), np.uint8))
    code = ("import sys; from mipwarp.tools.rectify import main; "
            f"sys.exit(main({[str(tmp_path / 'in.png'), str(tmp_path / 'out.jpg'), '--corners', '0,0,31,0,31,23,0,23', '--depth', 'float']!r}))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "3 channels, uint8, 1 MIP level in the file\n" in r.stdout
    assert "out.jpg: 31x23, uint8 (the file format cannot hold float)\n" in r.stdout
    # `| head -0`: the reader is gone before the report; the file is written, the exit code 0, stderr quiet.
    reader = subprocess.Popen([sys.executable, "-c", code.replace("out.jpg", "piped.png")], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
    reader.stdout.close()
    assert reader.wait(timeout=120) == 0
    assert reader.stderr.read() == ""
    assert os.path.exists(tmp_path / "piped.png")


@pytest.mark.parametrize("prog", ["mipwarp-rectify", "mipwarp-plane"])
def test_a_single_image_tool_never_writes_its_input_and_replaces_an_output_only_with_overwrite(tmp_path, prog):
    from mipwarp.tools import _io
    source = str(tmp_path / "p2.png")
    _io.write_image(source, np.full((24, 32, 3), 100, np.uint8))
    before = open(source, "rb").read()
    tail = ["--corners", "0,0,31,0,31,23,0,23"] if prog == "mipwarp-rectify" else []
    main = {"mipwarp-rectify": rectify.main, "mipwarp-plane": plane.main}[prog]
    for extra in ([], ["--overwrite"]):  # the 'mipwarp-rectify p2.jpg p2.jpg --size 10x10'
        assert main([source, str(tmp_path / "." / "p2.png"), "--size", "10x10"] + tail + extra) == 1
    assert open(source, "rb").read() == before
    out = str(tmp_path / "out.png")
    _io.write_image(out, np.zeros((4, 4, 3), np.uint8))
    assert main([source, out, "--size", "10x10"] + tail) == 1
    assert _io.read_image(out)[0].shape == (4, 4, 3)
    assert main([source, out, "--size", "10x10", "--overwrite"] + tail) == 0
    assert _io.read_image(out)[0].shape[:2] == (10, 10)
