"""mipwarp's default filter against ImageMagick's EWA and OpenImageIO on the quality harness's scenes.

    python3 bench/bench_reference.py [--cache .cache/quality]

The scenes, the references and the peers' outputs and times are the quality
harness's (bench/quality/, which caches them under --cache when it runs:
ImageMagick takes about a minute a scene). This times mipwarp on the same
scenes and outputs (as the harness times it: one thread, medians of --repeats
rounds of calls, the pyramid built each call) and prints, per scene, each method's time and PSNR against
the harness's box reference, one JSON object per line, for run_perf.py.
"""
import argparse
import functools
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "quality"))
import methods  # noqa: E402
import run  # noqa: E402
import scenes  # noqa: E402
from methods import mipwarp  # noqa: E402

PEERS = ["ImageMagick EWA", "OIIO aniso"]
OURS = {"mipwarp GAUSSIAN M=32 (default)": {}, "mipwarp TRILINEAR": {"filter": mipwarp.FILTER_TRILINEAR}}


def load(cache, name):
    path = os.path.join(cache, name)
    if not os.path.exists(path + ".npy"):
        return None, None
    seconds = None
    if os.path.exists(path + ".json"):
        with open(path + ".json") as f:
            seconds = json.load(f)["seconds"]
    return np.load(path + ".npy"), seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache", default=".cache/quality", help="the quality harness's cache")
    ap.add_argument("--samples", type=int, default=32, help="the references' samples per axis, as the harness ran")
    ap.add_argument("--repeats", type=int, default=11, help="rounds of calls whose median times each method")
    args = ap.parse_args()
    # One thread, as ImageMagick gets under MAGICK_THREAD_LIMIT=1 (see run_perf.py's page).
    mipwarp.setNumThreads(1)
    for scene in scenes.make_scenes():
        key = run.scene_key(scene)
        ref, _ = load(args.cache, f"ref_box_S{args.samples}_{key}")
        if ref is None:
            print(json.dumps({"kind": "reference_missing", "scene": scene.name}), flush=True)
            continue
        calls = {label: functools.partial(methods.ours(**params), scene) for label, params in OURS.items()}
        images = {label: call() for label, call in calls.items()}
        times = methods.median_times(calls, args.repeats)
        for label, image in images.items():
            print(json.dumps({"kind": "reference", "scene": scene.name, "method": label, "ms": 1e3 * times[label],
                              "psnr": run.psnr(ref, image)}), flush=True)
        for label in PEERS:
            image, seconds = load(args.cache, f"{run.slug(label)}_{key}")
            if image is not None:
                print(json.dumps({"kind": "reference", "scene": scene.name, "method": label, "ms": 1e3 * seconds,
                                  "psnr": run.psnr(ref, image)}), flush=True)


if __name__ == "__main__":
    main()
