"""What a new user met (issue 32), each mended: --outdir made as the help's
example expects, the size's limit stated, the texel budget's range and a yaw
out of range refused in one line in the C++ twins' words
(CommandLine.BadValuesAreRefusedInOneLineSayingWhatIsAllowed), --log added to
by --resume, and Mipmap.level's index in its message."""

import json

import numpy as np
import pytest

import mipwarp
from mipwarp.tools import _io, batch, plane, rectify
from test_tools_batch import make_inputs


@pytest.fixture
def texture(tmp_path):
    path = str(tmp_path / "in.png")
    _io.write_image(path, np.zeros((24, 32, 3), np.uint8))
    return path


@pytest.mark.parametrize("tool, prog, args, message", [
    (rectify, "mipwarp-rectify", ["--corners", "1,1,30,2,29,20,2,21", "--size", "100000x100000"],
     "bad size '100000x100000': each side may be at most 65536"),
    (plane, "mipwarp-plane", ["--texels", "2000"], "--texels 2000: the texel budget must be in [1, 1024]"),
    (plane, "mipwarp-plane", ["--yaw", "1e308"], "the yaw must be in [-360, 360] degrees"),
])
def test_bad_values_are_refused_in_one_line_saying_what_is_allowed(tmp_path, texture, capsys, tool, prog, args,
                                                                    message):
    assert tool.main([texture, str(tmp_path / "out.png")] + args) == 1
    assert capsys.readouterr().err == f"{prog}: error: {message}\n"
    assert not (tmp_path / "out.png").exists()


def test_the_outdir_of_the_helps_example_is_made(tmp_path):
    inputs = make_inputs(tmp_path, 2)
    out = tmp_path / "out"
    assert batch.main(inputs + ["--homography", "1,0,0,0,1,0,0,0,1", "--outdir", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["in0.png", "in1.png"]


def test_an_outdir_whose_parent_is_missing_is_one_error(tmp_path, capsys):
    inputs = make_inputs(tmp_path, 1)
    out = tmp_path / "no" / "out"
    assert batch.main(inputs + ["--homography", "1,0,0,0,1,0,0,0,1", "--outdir", str(out), "--quiet"]) == 1
    assert f"cannot make the output folder '{out}': No such file or directory" in capsys.readouterr().err


def test_resume_adds_to_the_log_of_the_run_it_finishes(tmp_path):
    inputs = make_inputs(tmp_path, 2)
    out, log = tmp_path / "out", tmp_path / "run.jsonl"
    common = ["--homography", "1,0,0,0,1,0,0,0,1", "--outdir", str(out), "--quiet", "--log", str(log)]
    assert batch.main(inputs[:1] + common) == 0
    assert batch.main(inputs + common + ["--resume"]) == 0
    records = [json.loads(line) for line in log.read_text().splitlines()]
    assert [(r["input"], r["status"]) for r in records] == [(inputs[0], "written"), (inputs[0], "skipped"),
                                                            (inputs[1], "written")]


def test_a_level_out_of_range_is_named_by_its_index():
    pyramid = mipwarp.Mipmap(np.zeros((8, 8), np.uint8))
    with pytest.raises(ValueError, match="no level 99 in 4 levels"):
        pyramid.level(99)
