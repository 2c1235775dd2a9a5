"""mipwarp-batch: one or per-file homographies, a shared Mipmap per source,
failures that do not stop the rest, a local pool and a Dask cluster; no data
lost (outputs of their own, inputs never overwritten, existing outputs only with
--overwrite); one line for a Dask cluster that cannot run the jobs."""

import csv
import json
import os
import socket
import subprocess
import sys

import numpy as np
import pytest

from mipwarp.tools import _common, _dask, _io, batch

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
    source = _common.read_source(path)
    size = size or (source.level0.shape[1], source.level0.shape[0])
    return _common.stored(_common.warp(source, np.reshape(homography, (3, 3)), size), source, path)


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
            {"input": inputs[1], "output": str(tmp_path / "e.png"), "homography": H}]
    (tmp_path / "jobs.json").write_text(json.dumps(jobs))

    reads = []
    read_source = _common.read_source
    monkeypatch.setattr(_common, "read_source", lambda p, *limit: reads.append(p) or read_source(p, *limit))
    args = batch.parser().parse_args(["--list", str(tmp_path / "jobs.json")])
    options = batch.Options()
    results = [r for g in batch.plan(args) for r in batch.run_group(g, options)]
    assert reads == [inputs[0], str(tmp_path / "missing.png"), inputs[1]]  # one pyramid per source
    errors = {os.path.basename(r.output): r.error for r in results}
    assert errors["a.png"] is None and errors["b.tif"] is None and errors["e.png"] is None
    assert "no such file" in errors["c.png"]
    assert np.array_equal(_io.read_image(str(tmp_path / "b.tif"))[0], expected(inputs[0], np.eye(3), (8, 8)))

    os.remove(tmp_path / "a.png")
    assert batch.main(["--list", str(tmp_path / "jobs.json"), "--jobs", "1", "--quiet", "--overwrite"]) == 1
    captured = capsys.readouterr()
    assert "3 written, 1 failed, from 3 sources" in captured.out
    assert captured.err.count("mipwarp-batch: failed:") == 1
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


def run(args, capsys):
    """batch.main's exit code and its stderr."""
    code = batch.main(args)
    return code, capsys.readouterr().err


def test_two_inputs_with_one_name_are_refused_before_any_work(tmp_path, capsys):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    (tmp_path / "out").mkdir()
    a, b = make_inputs(tmp_path / "a", 1)[0], make_inputs(tmp_path / "b", 1)[0]  # both in0.png
    code, err = run([a, b, "--homography", ",".join(map(str, H)), "--outdir", str(tmp_path / "out"), "--quiet"],
                    capsys)
    assert code == 1 and err.count("\n") == 1
    assert f"'{a}' and '{b}' would both be written to" in err
    assert os.listdir(tmp_path / "out") == []


def test_an_input_is_never_overwritten(tmp_path, capsys):
    inputs = make_inputs(tmp_path, 2)
    before = [open(p, "rb").read() for p in inputs]
    for extra in ([], ["--overwrite"]):
        code, err = run(inputs + ["--homography", ",".join(map(str, H)), "--outdir", str(tmp_path), "--quiet"] + extra,
                        capsys)
        assert code == 1 and f"the output '{os.path.join(str(tmp_path), 'in0.png')}' is an input" in err
    # Nor by a list whose second job writes the first one's input.
    jobs = [{"input": inputs[0], "output": str(tmp_path / "x.png"), "homography": H},
            {"input": inputs[1], "output": str(tmp_path / "." / "in0.png"), "homography": H}]
    (tmp_path / "jobs.json").write_text(json.dumps(jobs))
    code, err = run(["--list", str(tmp_path / "jobs.json"), "--quiet", "--overwrite"], capsys)
    assert code == 1 and "is an input: mipwarp-batch never overwrites its inputs" in err
    assert [open(p, "rb").read() for p in inputs] == before
    assert sorted(os.listdir(tmp_path)) == ["in0.png", "in1.png", "jobs.json"]


def test_an_existing_output_is_replaced_only_with_overwrite(tmp_path, capsys):
    inputs = make_inputs(tmp_path, 2)
    out = tmp_path / "out"
    out.mkdir()
    kept = np.full((5, 5, 3), 7, np.uint8)
    _io.write_image(str(out / "in1.png"), kept)
    args = inputs + ["--homography", ",".join(map(str, H)), "--outdir", str(out), "--quiet", "--jobs", "1"]
    code, err = run(args, capsys)
    assert code == 1 and f"the output '{out / 'in1.png'}' exists: give --overwrite to replace it" in err
    assert os.listdir(out) == ["in1.png"] and np.array_equal(_io.read_image(str(out / "in1.png"))[0], kept)
    assert batch.main(args + ["--overwrite"]) == 0
    assert np.array_equal(_io.read_image(str(out / "in1.png"))[0], expected(inputs[1], H))


@pytest.mark.parametrize("jobs, message", [
    (None, "no input images"),
    ([], "holds no jobs"),
])
def test_no_inputs_is_an_error(tmp_path, capsys, jobs, message):
    if jobs is None:
        args = ["--homography", ",".join(map(str, H)), "--outdir", str(tmp_path)]
    else:
        (tmp_path / "jobs.json").write_text(json.dumps(jobs))
        args = ["--list", str(tmp_path / "jobs.json")]
    code, err = run(args + ["--quiet"], capsys)
    assert code == 1 and message in err and err.count("\n") == 1


# A Dask worker on a machine without mipwarp: `import mipwarp` fails there.
WORKER_WITHOUT_MIPWARP = """
import asyncio, sys
sys.modules["mipwarp"] = None
from distributed import Worker

async def serve():
    async with Worker(sys.argv[1], nthreads=1) as worker:
        await worker.finished()

asyncio.run(serve())
"""


def test_a_dask_worker_without_mipwarp_is_one_line(tmp_path, capsys):
    distributed = pytest.importorskip("distributed")
    inputs = make_inputs(tmp_path, 1)
    (tmp_path / "out").mkdir()
    with distributed.LocalCluster(n_workers=0, processes=False, protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:  # tcp: reachable from the worker process
        worker = subprocess.Popen([sys.executable, "-c", WORKER_WITHOUT_MIPWARP, cluster.scheduler_address],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            with distributed.Client(cluster) as client:
                client.wait_for_workers(1, timeout=120)  # a bound for a stalled start, not a measure
                (address,) = client.scheduler_info()["workers"]
            code, err = run(inputs + ["--homography", ",".join(map(str, H)), "--outdir", str(tmp_path / "out"),
                                      "--size", "8x8", "--scheduler", cluster.scheduler_address, "--quiet"], capsys)
        finally:
            worker.kill()
            worker.wait()
    assert code == 1
    assert err == (f"mipwarp-batch: error: the Dask worker {address} of the scheduler at {cluster.scheduler_address} "
                   "cannot import mipwarp: install mipwarp (with OpenImageIO) there\n")
    assert os.listdir(tmp_path / "out") == []


def test_an_unreachable_scheduler_fails_in_one_line_after_saying_so(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    inputs = make_inputs(tmp_path, 1)
    (tmp_path / "out").mkdir()
    with socket.socket() as closed:  # bound but not listening: connections to it are refused
        closed.bind(("127.0.0.1", 0))
        address = "tcp://127.0.0.1:%d" % closed.getsockname()[1]
        monkeypatch.setattr(_dask, "CONNECT_TIMEOUT", 1)
        code, err = run(inputs + ["--homography", ",".join(map(str, H)), "--outdir", str(tmp_path / "out"),
                                  "--scheduler", address], capsys)
    assert code == 1
    connecting, failed = err.splitlines()
    assert connecting == f"mipwarp-batch: connecting to the Dask scheduler at {address} ..."
    assert failed.startswith(f"mipwarp-batch: error: cannot connect to the Dask scheduler at {address}: ")
    assert "after 1 s" in failed
