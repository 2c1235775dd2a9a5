"""Runs albumentations 2.0.8's tests on cv2's warps and on mipwarp's, and lists the failures mipwarp adds.

    python tests/clients/run_albumentations.py [--source DIR] [--workers N] [--fresh] [--work DIR]

(tests/clients/albumentations.sh installs what this needs first.) The tests
are albumentations' own at tag 2.0.8; its sdist does not ship them, and they
are not kept in this repository. They are read from --source or
$ALBUMENTATIONS_SRC (a checkout of the tag), else from the cache folder
~/.cache/mipwarp/albumentations-2.0.8, cloned there from GitHub if it is
missing. They are copied to the work folder, where test_core.py loses the
torch cases of test_get_shape so that torch is not needed (test_pytorch.py
and transforms3d/test_pytorch.py, all about torch, are left out). The plain
run (cv2's warps) covers the whole suite and is kept in the work folder until
the versions or the tests change (--fresh redoes it); the replaced run covers
the tests that reached a warp in it. A failure is added when a test that did
not fail on cv2 fails on mipwarp; each is run once more on cv2 to rule out a
flaky test. Exits 1 if any failure is added.
"""

import argparse
import collections
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import time
from importlib.metadata import version
from pathlib import Path

HERE = Path(__file__).resolve().parent
CACHE = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "mipwarp"
REPOSITORY = "https://github.com/albumentations-team/albumentations"
TAG = "2.0.8"
TESTS_DIGEST = "c3baae7d62d907b86b582e728e01fd92c15ff364f09b22d70a34f1f7687e84e8"  # tests/ at the tag
LEFT_OUT = ["tests/test_pytorch.py", "tests/transforms3d/test_pytorch.py"]


def without_torch(text):
    """test_core.py without its torch import and the torch cases of test_get_shape."""
    cases = re.compile(r'\n *# Test torch (image|volume) formats\n(?: *\(\n *\{"\w+": torch\.zeros\([^)]*\)\},.*\n'
                       r' *\{[^}]*\},\n *\),\n)+')
    text, n = cases.subn("\n", text.replace("\nimport torch\n", "\n", 1))
    assert n == 2 and "torch" not in text, "test_core.py is not 2.0.8's"
    return text


def digest(folder):
    """A hash of every file's path and bytes below `folder`."""
    h = hashlib.sha256()
    for f in sorted(folder.rglob("*")):
        if f.is_file() and "__pycache__" not in f.parts:
            h.update(str(f.relative_to(folder)).encode() + b"\0" + f.read_bytes())
    return h.hexdigest()


def source(given):
    """The albumentations checkout: given, or the cache's, cloned where it is missing."""
    folder = Path(given) if given else CACHE / f"albumentations-{TAG}"
    if not given and not (folder / "tests").is_dir():
        print(f"cloning albumentations {TAG} into {folder}", flush=True)
        shutil.rmtree(folder, ignore_errors=True)
        clone = ["git", "clone", "-q", "--depth", "1", "--branch", TAG, REPOSITORY, str(folder)]
        if subprocess.run(clone).returncode != 0:
            sys.exit(f"could not clone {REPOSITORY}; give a checkout of tag {TAG} with --source or ALBUMENTATIONS_SRC")
    if not (folder / "tests").is_dir() or digest(folder / "tests") != TESTS_DIGEST:
        sys.exit(f"{folder}/tests is not albumentations {TAG}'s tests folder")
    return folder


def prepare(checkout, work):
    tree = work / f"albumentations-{TAG}"
    shutil.rmtree(tree, ignore_errors=True)
    shutil.copytree(checkout / "tests", tree / "tests")
    core = tree / "tests" / "test_core.py"
    core.write_text(without_torch(core.read_text()))
    (tree / "pytest.ini").write_text("[pytest]\n")  # the root: no configuration of mipwarp's applies
    return tree


def plain_key(tree):
    """What the plain run's results depend on: the tests and every package on the path, not mipwarp."""
    packages = ["albumentations", "albucore", "opencv-python-headless", "numpy", "scipy", "pytest"]
    return {"tests": digest(tree), "python": sys.version.split()[0],
            **{p: version(p) for p in packages}}


def pytest(tree, warps, results, workers, only=None):
    """One run of the suite with the plugin; returns the results it wrote and the run's last line."""
    log = results.with_suffix(".log")
    command = [sys.executable, "-m", "pytest", "tests", "-p", "mipwarp_cv2", f"--warps={warps}",
               f"--warp-results={results}", "-q", "-p", "no:cacheprovider", *[f"--ignore={p}" for p in LEFT_OUT]]
    if workers > 1:
        command += ["-n", str(workers)]
    if only:
        command += [f"--only-reaching={only}"]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(HERE), os.environ.get("PYTHONPATH")])),
               PYTHONDONTWRITEBYTECODE="1")
    start = time.monotonic()
    with open(log, "w") as out:
        code = subprocess.run(command, cwd=tree, env=env, stdout=out, stderr=subprocess.STDOUT).returncode
    lines = log.read_text().strip().splitlines()
    if code not in (0, 1) or not results.exists():  # 0: all passed, 1: some failed
        sys.exit(f"pytest exited {code}; see {log}:\n" + "\n".join(lines[-20:]))
    print(f"  {warps}: {lines[-1].strip('= ')} ({time.monotonic() - start:.0f} s; log {log})", flush=True)
    return json.loads(results.read_text())["tests"]


def failed(tests):
    return {t for t, r in tests.items() if r["outcome"] == "failed"}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workers", type=int, default=os.cpu_count(), help="pytest-xdist workers (default: one per core)")
    parser.add_argument("--fresh", action="store_true", help="redo the plain run even if its results are kept")
    parser.add_argument("--source", default=os.environ.get("ALBUMENTATIONS_SRC"),
                        help=f"a checkout of albumentations at tag {TAG} (default: $ALBUMENTATIONS_SRC, else the cache's)")
    parser.add_argument("--work", type=Path, default=CACHE / f"albumentations-{TAG}-run",
                        help="the work folder: the tests' copy, logs and results (default: %(default)s)")
    args = parser.parse_args()
    work = args.work.resolve()
    work.mkdir(parents=True, exist_ok=True)
    tree = prepare(source(args.source), work)

    plain_results, key_file = work / "cv2.json", work / "cv2.key.json"
    key = plain_key(tree)
    print(f"albumentations {key['albumentations']}, albucore {key['albucore']}, cv2 {key['opencv-python-headless']}, "
          f"{args.workers} workers")
    if not args.fresh and plain_results.exists() and key_file.exists() and json.loads(key_file.read_text()) == key:
        plain = json.loads(plain_results.read_text())["tests"]
        print(f"  cv2: kept from an earlier run of the same tests and versions ({plain_results})")
    else:
        key_file.unlink(missing_ok=True)
        plain = pytest(tree, "cv2", plain_results, args.workers)
        key_file.write_text(json.dumps(key))
    reaching = {t for t, r in plain.items() if r["warp_calls"]}
    replaced = pytest(tree, "mipwarp", work / "mipwarp.json", args.workers, only=plain_results)

    added = sorted(failed(replaced) - failed(plain))
    flaky = set()
    if added:
        rerun = work / "added.json"
        rerun.write_text(json.dumps({"tests": {t: {"warp_calls": 1} for t in added}}))
        flaky = failed(pytest(tree, "cv2", work / "added-on-cv2.json", min(args.workers, len(added)), only=rerun))
        added = [t for t in added if t not in flaky]

    print(f"\n{len(plain)} tests; on cv2's warps {len(failed(plain))} fail; {len(reaching)} reach a warp, "
          f"of which {len(failed(plain) & reaching)} fail on cv2 and {len(failed(replaced))} on mipwarp's.")
    if flaky:
        print(f"{len(flaky)} failing on mipwarp failed on cv2 too when run again (flaky, not counted):")
        for t in sorted(flaky):
            print("  ", t)
    print(f"Failures mipwarp adds: {len(added)}")
    by_message = collections.defaultdict(list)
    for t in added:
        by_message[replaced[t]["message"]].append(t)
    for message, tests in sorted(by_message.items(), key=lambda m: -len(m[1])):
        print(f"\n{len(tests)} x {message}")
        for t in tests:
            print("    ", t)
    return 1 if added else 0


if __name__ == "__main__":
    sys.exit(main())
