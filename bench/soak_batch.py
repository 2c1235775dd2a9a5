"""A soak run of mipwarp-batch on a real local Dask cluster (not a test: it
takes minutes and prints what it measured). 2,000 small images on a
LocalCluster of 2 worker processes; once half the outputs exist, one worker is
killed (SIGKILL, as the OOM killer does); the run ends, then the same command
with --resume finishes what it did not write. The outputs must be byte for
byte those of a serial run (one local worker), with no temporary left.

    python3 bench/soak_batch.py [--images 2000] [--keep FOLDER]

Prints one JSON object: the counts and seconds of each phase.
"""

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

import distributed
from mipwarp.tools import _io

H = "0.9,0.05,2,-0.03,0.95,1,0.0004,0.0002,1"


def command(inputs_list, *extra):
    return [sys.executable, "-m", "mipwarp.tools.batch", "--list", inputs_list, "--quiet", *extra]


def counts(text):
    m = re.search(r"(\d+) written, (\d+) failed(?:, (\d+) skipped)?", text)
    return {"written": int(m[1]), "failed": int(m[2]), "skipped": int(m[3] or 0)} if m else {"line": text}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--images", type=int, default=2000)
    ap.add_argument("--keep", help="work in this folder and keep it (default: a temporary one, removed)")
    a = ap.parse_args()
    root = a.keep or tempfile.mkdtemp(prefix="mipwarp_soak_")
    for d in ("in", "serial", "out"):
        shutil.rmtree(os.path.join(root, d), ignore_errors=True)
        os.makedirs(os.path.join(root, d))
    rng = np.random.default_rng(0)
    jobs = {}
    for i in range(a.images):
        name = f"img{i:05d}.png"
        _io.write_image(os.path.join(root, "in", name), (rng.random((48, 64, 3)) * 255).astype(np.uint8))
        for d in ("serial", "out"):
            jobs.setdefault(d, []).append({"input": os.path.join(root, "in", name),
                                           "output": os.path.join(root, d, name), "homography": H})
    for d, records in jobs.items():
        with open(os.path.join(root, f"{d}.json"), "w") as f:
            json.dump(records, f)
    report = {"images": a.images, "cpus": os.cpu_count()}

    start = time.perf_counter()
    r = subprocess.run(command(os.path.join(root, "serial.json"), "--jobs", "1"), capture_output=True,
                       text=True)
    report["serial"] = {"seconds": round(time.perf_counter() - start, 2), "exit": r.returncode, **counts(r.stdout)}

    out = os.path.join(root, "out")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            pids = client.run(os.getpid)
        start = time.perf_counter()
        run = subprocess.Popen(command(os.path.join(root, "out.json"), "--scheduler", cluster.scheduler_address,
                                       "--log", os.path.join(root, "dask.jsonl")),
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        while len(os.listdir(out)) < a.images // 2 and run.poll() is None:
            time.sleep(0.05)
        killed_at = len(os.listdir(out))
        victim = sorted(pids.values())[0]
        os.kill(victim, signal.SIGKILL)
        stdout, stderr = run.communicate()
        report["dask"] = {"seconds": round(time.perf_counter() - start, 2), "exit": run.returncode,
                          "worker_killed_at_outputs": killed_at, **counts(stdout),
                          "failures": [line for line in stderr.splitlines() if ": failed: " in line][:3]}
        start = time.perf_counter()
        r = subprocess.run(command(os.path.join(root, "out.json"), "--scheduler", cluster.scheduler_address,
                                   "--resume"), capture_output=True, text=True)
        report["resume"] = {"seconds": round(time.perf_counter() - start, 2), "exit": r.returncode,
                            **counts(r.stdout)}

    names = sorted(os.listdir(os.path.join(root, "serial")))
    left = sorted(os.listdir(out))
    same = sum(open(os.path.join(root, "serial", n), "rb").read() == open(os.path.join(out, n), "rb").read()
               for n in names if n in left)
    report["outputs"] = {"serial": len(names), "resumed": len(left), "identical_bytes": same,
                         "temporaries": [n for n in left if n.startswith(".")]}
    print(json.dumps(report))
    if not a.keep:
        shutil.rmtree(root)
    return 0 if same == a.images == len(left) else 1


if __name__ == "__main__":
    sys.exit(main())
