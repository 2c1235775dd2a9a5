"""mipwarp-batch: one or per-file homographies, a shared Mipmap per source,
failures that do not stop the rest, a local pool and a Dask cluster."""

import csv
import json
import os

import numpy as np
import pytest

import mipwarp
from mipwarp.tools import _common, _io, batch

H = [0.5, 0.1, 2, -0.05, 0.6, 1, 0.001, 0.002, 1]


def make_inputs(folder, n=3):
    paths = []
    for i in range(n):
        p = str(folder / f"in{i}.png")
        img = (np.random.default_rng(i).random((24, 32, 3)) * 255).astype(np.uint8)
        _io.write_image(p, img)
        paths.append(p)
    return paths


def expected(path, homography, size=None):
    source, _ = _io.read_image(path)
    size = size or (source.shape[1], source.shape[0])
    return _common.warp(mipwarp.Mipmap(source), source, np.reshape(homography, (3, 3)), size)


def test_one_homography_for_many_files_in_a_process_pool(tmp_path, capsys):
    inputs = make_inputs(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    code = batch.main(inputs + ["--homography", ",".join(map(str, H)), "--outdir", str(out), "--size", "20x16",
                                "--jobs", "2", "--quiet"])
    assert code == 0
    assert "3 written, 0 failed" in capsys.readouterr().out
    for p in inputs:
        got, _ = _io.read_image(str(out / os.path.basename(p)))
        assert np.array_equal(got, expected(p, H, (20, 16)))


def test_a_json_list_shares_one_mipmap_per_source_and_failures_do_not_stop_the_rest(tmp_path, capsys, monkeypatch):
    inputs = make_inputs(tmp_path, 2)
    jobs = [{"input": inputs[0], "output": str(tmp_path / "a.png"), "homography": H},
            {"input": inputs[0], "output": str(tmp_path / "b.tif"), "homography": np.eye(3).tolist(), "size": "8x8"},
            {"input": str(tmp_path / "missing.png"), "output": str(tmp_path / "c.png"), "homography": H},
            {"input": inputs[1], "output": str(tmp_path / "nowhere" / "d.png"), "homography": H},
            {"input": inputs[1], "output": str(tmp_path / "e.png"), "homography": H}]
    (tmp_path / "jobs.json").write_text(json.dumps(jobs))

    reads = []
    read_mipmap = batch.read_mipmap
    monkeypatch.setattr(batch, "read_mipmap", lambda p: reads.append(p) or read_mipmap(p))
    args = batch.parser().parse_args(["--list", str(tmp_path / "jobs.json")])
    options = batch.Options()
    results = [r for g in batch.plan(args) for r in batch.run_group(g, options)]
    assert reads == [inputs[0], str(tmp_path / "missing.png"), inputs[1]]  # one pyramid per source
    errors = {os.path.basename(out): err for out, err in results}
    assert errors["a.png"] is None and errors["b.tif"] is None and errors["e.png"] is None
    assert "no such file" in errors["c.png"] and "does not exist" in errors["d.png"]
    assert np.array_equal(_io.read_image(str(tmp_path / "b.tif"))[0], expected(inputs[0], np.eye(3), (8, 8)))

    os.remove(tmp_path / "a.png")
    assert batch.main(["--list", str(tmp_path / "jobs.json"), "--jobs", "1", "--quiet"]) == 1
    captured = capsys.readouterr()
    assert "3 written, 2 failed, from 3 sources" in captured.out
    assert captured.err.count("mipwarp-batch: failed:") == 2
    assert np.array_equal(_io.read_image(str(tmp_path / "a.png"))[0], expected(inputs[0], H))


def test_a_csv_list_with_one_column_per_coefficient(tmp_path):
    inputs = make_inputs(tmp_path, 2)
    with open(tmp_path / "jobs.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["input", "output"] + [f"h{r}{k}" for r in range(3) for k in range(3)])
        for i, p in enumerate(inputs):
            w.writerow([p, str(tmp_path / f"out{i}.exr")] + H)
    assert batch.main(["--list", str(tmp_path / "jobs.csv"), "--depth", "float", "--jobs", "1", "--quiet"]) == 0
    for i, p in enumerate(inputs):
        got, fmt = _io.read_image(str(tmp_path / f"out{i}.exr"))
        assert fmt == "float" and np.abs(got - expected(p, H) / 255.0).max() <= 1e-6


@pytest.mark.parametrize("jobs, message", [
    ([{"output": "x.png", "homography": H}], "job 1: no input"),
    ([{"input": "a.png", "output": "x.png", "homography": [1, 2, 3]}], "needs 9 numbers"),
    ([{"input": "a.png", "output": "x.png"}], "no homography"),
])
def test_a_bad_list_is_refused_before_any_work(tmp_path, capsys, jobs, message):
    (tmp_path / "jobs.json").write_text(json.dumps(jobs))
    assert batch.main(["--list", str(tmp_path / "jobs.json"), "--quiet"]) == 1
    assert message in capsys.readouterr().err


def test_the_same_job_runs_on_a_dask_cluster(tmp_path, capsys):
    distributed = pytest.importorskip("distributed")
    inputs = make_inputs(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=2,
                                  dashboard_address=None) as cluster:
        code = batch.main(inputs + [str(tmp_path / "missing.png"), "--homography", ",".join(map(str, H)),
                                    "--outdir", str(out), "--scheduler", cluster.scheduler_address, "--quiet"])
    assert code == 1
    assert "3 written, 1 failed, from 4 sources" in capsys.readouterr().out
    for p in inputs:
        assert np.array_equal(_io.read_image(str(out / os.path.basename(p)))[0], expected(p, H))
