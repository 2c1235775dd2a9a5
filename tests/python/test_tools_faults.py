"""mipwarp-batch under faults, as a campaign: a worker killed (SIGKILL) while it
holds a job, on the local pool and on a real Dask LocalCluster of processes;
broken inputs among good ones; a full disk; an output folder made read-only;
SIGINT and SIGTERM. After each: every good input has a complete output,
byte for byte the one a serial run writes, no temporary is left, the failures
are named, the exit code says what happened, and --resume finishes the rest.

No timing assertion: the tests wait on events (a held worker's marker file, a
process's exit), each wait bounded only so that a stalled run fails instead of
hanging CI. The faults are made at a known point by fault_hooks/sitecustomize.py.
"""

import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from mipwarp.tools import _io, batch
from test_tools_batch import H, make_inputs

HOOKS = os.path.join(os.path.dirname(__file__), "fault_hooks")
HOMOGRAPHY = ",".join(map(str, H))

#: Seconds any wait may take before the test fails: a bound for a stalled run, never a measure.
BOUND = 120


def wait_for(predicate, what):
    deadline = time.monotonic() + BOUND
    while not (found := predicate()):
        assert time.monotonic() < deadline, f"{what}: not within {BOUND} s"
        time.sleep(0.01)
    return found


def serial_outputs(inputs, folder):
    """The bytes of each output of a serial run (one worker) of the same job: the reference."""
    os.makedirs(folder)
    assert batch.main(inputs + ["--homography", HOMOGRAPHY, "--outdir", str(folder), "--jobs", "1", "--quiet"]) == 0
    return {name: open(os.path.join(folder, name), "rb").read() for name in os.listdir(folder)}


def assert_complete(out, reference, names):
    """Each of `names` is in `out`, the reference's bytes; nothing else is there (no temporary, no partial file)."""
    present = sorted(os.listdir(out))
    assert [p for p in present if p.startswith(".")] == [], present
    for name in names:
        assert open(os.path.join(out, name), "rb").read() == reference[name], name
    return present


def hook_env(hold=None):
    """The environment of a program whose workers hold the output `hold` (see fault_hooks)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([HOOKS] + sys.path), HOMOGRAPHY=HOMOGRAPHY)
    if hold:
        env.update(MIPWARP_TEST_HOLD=str(hold), MIPWARP_TEST_EVENTS=events(hold))
    return env


def events(hold):
    """The folder of the held workers' markers and the release, beside the output folder (which may turn read-only)."""
    folder = os.path.join(os.path.dirname(os.path.dirname(hold)), "events")
    os.makedirs(folder, exist_ok=True)
    return folder


def release(hold):
    open(os.path.join(events(hold), "release"), "w").close()


def start_batch(args, hold=None):
    """mipwarp-batch as a program in a process group of its own, its workers holding the output `hold`."""
    return subprocess.Popen([sys.executable, "-m", "mipwarp.tools.batch"] + args, env=hook_env(hold),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)


def finish(run):
    """The run's stdout and stderr once it ends; a run that outlives the bound is killed with its workers."""
    try:
        return run.communicate(timeout=BOUND)
    except subprocess.TimeoutExpired:
        os.killpg(run.pid, signal.SIGKILL)
        run.communicate()
        raise


def held_worker(hold, seen=()):
    """The pid of a worker holding `hold`, once one does (and is not in `seen`)."""
    def find():
        pids = [int(p.rsplit(".", 1)[1]) for p in glob.glob(os.path.join(events(hold), "held.*"))]
        return [p for p in pids if p not in seen]
    return wait_for(find, f"a worker holding {hold}")[0]


def resume(inputs, out):
    code = batch.main(inputs + ["--homography", HOMOGRAPHY, "--outdir", str(out), "--quiet", "--resume", "--jobs", "2"])
    return code


@pytest.fixture
def job(tmp_path):
    """Eight good inputs, the serial run's outputs of them, and an empty output folder."""
    inputs = make_inputs(tmp_path, 8)
    reference = serial_outputs(inputs, tmp_path / "serial")
    (tmp_path / "out").mkdir()
    return inputs, reference, tmp_path / "out"


def test_a_local_worker_killed_while_it_holds_a_job_is_replaced_and_the_job_run_again(job):
    inputs, reference, out = job
    hold = out / "in3.png"
    run = start_batch(inputs + ["--homography", HOMOGRAPHY, "--outdir", str(out), "--jobs", "2", "--quiet",
                                "--log", str(out.parent / "run.jsonl")], hold=hold)
    pid = held_worker(hold)
    assert glob.glob(str(out / ".in3.part*.png")), "the held worker's temporary is on disk"
    release(hold)  # the next try goes through
    os.kill(pid, signal.SIGKILL)
    stdout, stderr = finish(run)
    assert run.returncode == 0, stderr
    assert "8 written, 0 failed, from 8 sources" in stdout
    assert_complete(out, reference, reference)
    log = [json.loads(line) for line in open(out.parent / "run.jsonl")]
    assert sorted(r["output"] for r in log) == sorted(str(out / n) for n in reference)
    assert {r["status"] for r in log} == {"written"}


def test_a_job_whose_worker_dies_twice_fails_named_and_resume_finishes_it(job):
    inputs, reference, out = job
    hold = out / "in3.png"
    run = start_batch(inputs + ["--homography", HOMOGRAPHY, "--outdir", str(out), "--jobs", "2", "--quiet"],
                      hold=hold)
    first = held_worker(hold)
    os.kill(first, signal.SIGKILL)
    os.kill(held_worker(hold, seen={first}), signal.SIGKILL)  # the fresh worker of the retry
    stdout, stderr = finish(run)
    assert run.returncode == 1
    assert "7 written, 1 failed, from 8 sources" in stdout
    assert (f"failed: {hold}: {inputs[3]}: its worker was lost on each of 2 tries (the last killed by SIGKILL)"
            in stderr)
    assert stderr.splitlines()[-1].startswith(f"mipwarp-batch: 1 jobs failed, of the inputs {inputs[3]};")
    assert_complete(out, reference, set(reference) - {"in3.png"})
    assert resume(inputs, out) == 0
    assert assert_complete(out, reference, reference) == sorted(reference)


def test_a_dask_worker_killed_while_it_holds_a_job_is_retried_by_the_scheduler(job, monkeypatch):
    distributed = pytest.importorskip("distributed")
    import dask

    inputs, reference, out = job
    hold = out / "in3.png"
    # The workers are processes of their own, started with the hook on their path.
    for name, value in hook_env(hold).items():
        monkeypatch.setenv(name, value)
    with dask.config.set({"distributed.scheduler.allowed-failures": 1}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, protocol="tcp",
                                     host="127.0.0.1", dashboard_address=None) as cluster:
        run = start_batch(inputs + ["--homography", HOMOGRAPHY, "--outdir", str(out), "--quiet",
                                    "--scheduler", cluster.scheduler_address], hold=hold)
        pid = held_worker(hold)
        release(hold)
        os.kill(pid, signal.SIGKILL)
        stdout, stderr = finish(run)
    assert run.returncode == 0, stderr
    assert "8 written, 0 failed, from 8 sources" in stdout
    assert_complete(out, reference, reference)


def broken_inputs(folder, good):
    """A corrupt PNG (a flipped byte in its pixels' chunk), a truncated JPEG and TIFF (their first third), an empty file."""
    data = bytearray(open(good, "rb").read())
    data[len(data) // 2] ^= 0xFF
    paths = {"corrupt.png": bytes(data), "empty.png": b""}
    image = np.tile(_io.read_image(good)[0], (4, 4, 1))  # big enough that a third of it is past the headers
    for ext in ("jpg", "tif"):
        _io.write_image(str(folder / f"whole.{ext}"), image)
        whole = open(folder / f"whole.{ext}", "rb").read()
        os.remove(folder / f"whole.{ext}")
        paths[f"truncated.{ext}"] = whole[:len(whole) // 3]
    for name, content in paths.items():
        with open(folder / name, "wb") as f:
            f.write(content)
    return [str(folder / name) for name in paths]


def test_broken_inputs_fail_named_in_the_decoders_words_and_the_good_ones_are_written(job, capsys):
    inputs, reference, out = job
    broken = broken_inputs(out.parent, inputs[0])
    code = batch.main(inputs[:4] + broken + inputs[4:] + ["--homography", HOMOGRAPHY, "--outdir", str(out),
                                                          "--jobs", "2", "--quiet"])
    captured = capsys.readouterr()
    assert code == 1
    assert "8 written, 4 failed, from 12 sources" in captured.out
    failed = {line.split(": ")[2]: line for line in captured.err.splitlines() if ": failed: " in line}
    assert sorted(failed) == sorted(str(out / os.path.basename(p)) for p in broken)
    words = {"corrupt.png": "PNG read error: IDAT", "empty.png": "the file is empty (0 bytes)",
             "truncated.jpg": "Premature end of JPEG file", "truncated.tif": "Read error"}
    for name, said in words.items():
        assert said in failed[str(out / name)], failed[str(out / name)]
    assert assert_complete(out, reference, reference) == sorted(reference)  # nothing of the broken ones
    for p in broken:  # the user fixes them, and resumes
        shutil.copy(inputs[0], p)
    assert batch.main(inputs + broken + ["--homography", HOMOGRAPHY, "--outdir", str(out), "--quiet",
                                         "--resume"]) == 0
    assert "4 written, 0 failed, 8 skipped (their outputs exist), from 12 sources" in capsys.readouterr().out
    assert open(out / "corrupt.png", "rb").read() == reference["in0.png"]


def corrupt_pngs(folder):
    """A PNG with a flipped byte in its pixels (a bad CRC) and one cut to its first third."""
    good = str(folder / "good.png")
    _io.write_image(good, (np.random.default_rng(0).random((48, 64, 3)) * 255).astype(np.uint8))
    data = bytearray(open(good, "rb").read())
    data[len(data) // 2] ^= 0xFF
    (folder / "corrupt.png").write_bytes(bytes(data))
    (folder / "cut.png").write_bytes(bytes(data[:len(data) // 3]))
    return good, str(folder / "corrupt.png"), str(folder / "cut.png")


def run_tool(module, argv):
    """The tool run as a program: its stderr as a user sees it, libpng's lines included."""
    return subprocess.run([sys.executable, "-m", f"mipwarp.tools.{module}"] + argv, capture_output=True, text=True,
                          timeout=BOUND)


@pytest.mark.parametrize("broken, words", [("corrupt.png", "IDAT: CRC error"), ("cut.png", "hit end of file")])
def test_a_broken_png_is_reported_once_in_the_tools_words(tmp_path, broken, words):
    corrupt_pngs(tmp_path)
    path = str(tmp_path / broken)
    r = run_tool("rectify", [path, str(tmp_path / "out.png"), "--corners", "1,1,30,2,29,20,2,21"])
    assert r.returncode == 1
    assert r.stderr.startswith(f"mipwarp-rectify: error: cannot read '{path}': ") and "PNG read error" in r.stderr
    assert words in r.stderr and r.stderr.count("\n") == 1, r.stderr  # no "libpng error: ..." line
    assert not os.path.exists(tmp_path / "out.png")


def test_batch_reports_a_broken_png_once_without_libpngs_line(tmp_path):
    good, corrupt, cut = corrupt_pngs(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    r = run_tool("batch", [good, corrupt, cut, "--homography", "1,0,0,0,1,0,0,0,1", "--outdir", str(out),
                           "--jobs", "2", "--quiet"])
    assert r.returncode == 1
    lines = r.stderr.splitlines()  # a line per failure and the summary: no "libpng error: ..." line
    assert len(lines) == 3 and lines[2].startswith("mipwarp-batch: 2 jobs failed"), r.stderr
    failed = {line.split(": ")[2]: line for line in lines[:2]}
    assert failed[str(out / "corrupt.png")].endswith(f"cannot read '{corrupt}': PNG read error: IDAT: CRC error "
                                                     "PNG library error")
    assert f"cannot read '{cut}': " in failed[str(out / "cut.png")] and "hit end of file" in failed[str(out / "cut.png")]
    assert os.listdir(out) == ["good.png"]


def test_what_else_a_decoder_prints_is_passed_on(capfd):
    # Only libpng's error lines are dropped: anything else written to stderr while a file decodes stays.
    with _io._decoder_stderr():
        os.write(2, b"libpng error: IDAT: CRC error\nsomething else\n")
    assert capfd.readouterr().err == "something else\n"


def in_mount_namespace(script, *args, hold=None):
    """Runs a bash script in a mount namespace of its own (root, as .ci/wheel-test.sh), or skips."""
    if shutil.which("unshare") is None or os.geteuid() != 0:
        pytest.skip("needs root and unshare for a private mount")
    probe = subprocess.run(["unshare", "--mount", "--propagation", "private", "true"], capture_output=True)
    if probe.returncode != 0:
        pytest.skip(f"unshare --mount fails here: {probe.stderr.decode().strip()}")
    run = subprocess.Popen(["unshare", "--mount", "--propagation", "private", "bash", "-euc", script, "bash",
                            sys.executable] + [str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, env=hook_env(hold), start_new_session=True)
    stdout, stderr = finish(run)
    return subprocess.CompletedProcess(run.args, run.returncode, stdout, stderr)


# $1 python, $2 output folder, $3 the inputs' folder, $4 a copy of what the first run left, $5 the log.
FULL_DISK = """
mount -t tmpfs -o size=24k none "$2"
set +e
"$1" -m mipwarp.tools.batch "$3"/in*.png --homography "$HOMOGRAPHY" --outdir "$2" --jobs 2 --quiet --log "$5"
echo "first $?"
set -e
cp -a "$2"/. "$4"
mount -o remount,size=1m "$2"
"$1" -m mipwarp.tools.batch "$3"/in*.png --homography "$HOMOGRAPHY" --outdir "$2" --jobs 2 --quiet --resume
echo "resumed $?"
cp -a "$2"/. "$3"/after
"""


def test_a_full_disk_fails_the_jobs_that_do_not_fit_and_leaves_no_temporary(job):
    inputs, reference, out = job
    first = out.parent / "first"
    first.mkdir()
    (out.parent / "after").mkdir()
    r = in_mount_namespace(FULL_DISK, out, out.parent, first, out.parent / "run.jsonl")
    assert "first 1" in r.stdout and "resumed 0" in r.stdout, r.stdout + r.stderr
    log = [json.loads(line) for line in open(out.parent / "run.jsonl")]
    failed = [os.path.basename(x["output"]) for x in log if x["status"] == "failed"]
    written = [os.path.basename(x["output"]) for x in log if x["status"] == "written"]
    assert failed and written and len(failed) + len(written) == 8
    assert all("No space left on device" in x["error"] for x in log if x["status"] == "failed")
    assert all(f"failed: {out / name}:" in r.stderr for name in failed)
    assert assert_complete(first, reference, written) == sorted(written)
    assert assert_complete(out.parent / "after", reference, reference) == sorted(reference)


# $1 python, $2 output folder, $3 the inputs' folder, $4 the held workers' events, $5 a copy of what the first run
# left. Each wait is bounded by the test's timeout.
READ_ONLY = """
mount --bind "$2" "$2"
"$1" -m mipwarp.tools.batch "$3"/in*.png --homography "$HOMOGRAPHY" --outdir "$2" --jobs 1 --quiet 2>"$5.err" &
batch=$!
trap 'kill $batch 2>/dev/null || true' EXIT
until ls "$4"/held.* >/dev/null 2>&1; do sleep 0.01; done
mount -o remount,bind,ro "$2"
touch "$4/release"
set +e
wait $batch
echo "first $?"
set -e
cp -a "$2"/. "$5"
mount -o remount,bind,rw "$2"
MIPWARP_TEST_HOLD= "$1" -m mipwarp.tools.batch "$3"/in*.png --homography "$HOMOGRAPHY" --outdir "$2" --jobs 2 --quiet --resume
echo "resumed $?"
"""


def test_an_output_folder_made_read_only_mid_run_fails_the_rest_and_resume_finishes(job):
    inputs, reference, out = job
    first = out.parent / "first"
    first.mkdir()
    hold = out / "in3.png"
    r = in_mount_namespace(READ_ONLY, out, out.parent, events(hold), first, hold=hold)
    assert "first 1" in r.stdout and "resumed 0" in r.stdout, r.stdout + r.stderr
    err = open(f"{first}.err").read()
    # in0..in2 were written before; in3 was held as its folder became read-only; in4..in7 came after.
    assert f"failed: {hold}: cannot write '{hold}': Read-only file system" in err, err
    for name in ("in4.png", "in5.png", "in6.png", "in7.png"):
        assert f"failed: {out / name}: cannot write '{out / name}': folder '{out}' is not writable" in err, err
    left = sorted(os.listdir(first))
    assert [n for n in left if not n.startswith(".")] == ["in0.png", "in1.png", "in2.png"]
    for name in ("in0.png", "in1.png", "in2.png"):
        assert open(first / name, "rb").read() == reference[name]
    # The held job's temporary could not be removed from a read-only folder: the next run removed it.
    assert assert_complete(out, reference, reference) == sorted(reference)


@pytest.mark.parametrize("how, code", [("SIGINT to the process group", 130), ("SIGTERM to the main process", 143)])
def test_a_stop_signal_ends_the_run_with_one_line_and_resume_finishes_it(job, how, code):
    inputs, reference, out = job
    hold = out / "in0.png"  # the first job: the others are queued or running when the signal comes
    run = start_batch(inputs + ["--homography", HOMOGRAPHY, "--outdir", str(out), "--jobs", "2", "--quiet"],
                      hold=hold)
    held_worker(hold)
    if how.startswith("SIGINT"):
        os.killpg(run.pid, signal.SIGINT)
    else:
        os.kill(run.pid, signal.SIGTERM)
    stdout, stderr = finish(run)
    assert run.returncode == code, stderr
    name = signal.Signals(code - 128).name
    assert stdout == "" and stderr.count("\n") == 1, stderr
    written = [n for n in os.listdir(out) if not n.startswith(".")]
    assert "in0.png" not in written  # held: abandoned, and its temporary removed
    assert stderr.startswith(f"mipwarp-batch: stopped by {name}: {len(written)} written, 0 failed, "
                             f"{8 - len(written)} not run (")
    assert stderr.rstrip().endswith("the same command with --resume finishes the rest")
    assert_complete(out, reference, written)
    assert resume(inputs, out) == 0
    assert assert_complete(out, reference, reference) == sorted(reference)


def test_a_later_run_removes_only_the_temporaries_a_killed_run_left(tmp_path):
    outputs = [str(tmp_path / "a.png"), str(tmp_path / "b.tif")]
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    dead_pid = int(dead.stdout)
    stale = [_io.temporary_path(outputs[0], dead_pid), _io.temporary_path(outputs[1], dead_pid)]
    kept = [_io.temporary_path(outputs[0], os.getpid()),            # its writer runs
            _io.temporary_path(str(tmp_path / "other.png"), dead_pid),  # not an output of this run
            str(tmp_path / ".a.partial.png"), str(tmp_path / "a.part1.png")]  # not the pattern
    for p in stale + kept:
        open(p, "w").close()
    assert sorted(_io.remove_stale_temporaries(outputs)) == sorted(stale)
    assert sorted(os.listdir(tmp_path)) == sorted(os.path.basename(p) for p in kept)


def test_an_output_is_flushed_to_disk_before_its_rename(tmp_path, monkeypatch):
    events = []
    fsync, replace = os.fsync, os.replace
    monkeypatch.setattr(os, "fsync", lambda fd: events.append(("fsync", os.readlink(f"/proc/self/fd/{fd}"))) or
                        fsync(fd))
    monkeypatch.setattr(os, "replace", lambda a, b: events.append(("replace", str(a))) or replace(a, b))
    _io.write_image(str(tmp_path / "x.png"), np.zeros((4, 4, 3), np.uint8))
    temporary = _io.temporary_path(str(tmp_path / "x.png"))
    assert events == [("fsync", temporary), ("replace", temporary), ("fsync", str(tmp_path))]


def test_a_worker_that_hangs_is_killed_after_timeout_and_its_job_reported(job):
    inputs, reference, out = job
    hold = out / "in3.png"  # held on both tries: a job that never ends, as on a stalled network file system
    run = start_batch(inputs + ["--homography", HOMOGRAPHY, "--outdir", str(out), "--jobs", "2", "--quiet",
                                "--timeout", "1"], hold=hold)
    stdout, stderr = finish(run)
    assert run.returncode == 1
    assert "7 written, 1 failed, from 8 sources" in stdout
    assert (f"failed: {hold}: {inputs[3]}: its worker was lost on each of 2 tries (the last silent for 1 s "
            "(--timeout), so killed)") in stderr
    assert len(glob.glob(os.path.join(events(hold), "held.*"))) == 2  # two workers held it, each killed
    assert_complete(out, reference, set(reference) - {"in3.png"})
    assert resume(inputs, out) == 0
    assert assert_complete(out, reference, reference) == sorted(reference)
