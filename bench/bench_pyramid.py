"""Issue 25's two pyramid targets against cv2 in one process: the Mipmap build
against a cv2.pyrDown chain of the same levels (target <= 0.5x, 8UC3 and
32FC1; from a read-only array, which the Mipmap shares, and from a writable
one, which it copies first), and FILTER_TRILINEAR one-shot (the pyramid built inside the call)
against cv2.warpPerspective INTER_LINEAR of the same call (target <= 1.3x),
on bench/quality's minification scenes (float32, one channel, as there) and
on the same scenes in 8UC3.

    python3 bench/bench_pyramid.py [--reps 21] [--sizes 256,512,1024,4096] [--json out.json]

One thread for both (cv2.setNumThreads, mipwarp.setNumThreads). Each row's
calls run interleaved, one of each per round, starting one further along
each round (bench/quality's median_times); the figures are medians of the
process's CPU time per call. The
trilinear rows also time the call on a Mipmap built beforehand (the
per-pixel part) and the Mipmap alone, so that the one-shot's cost splits
into its pyramid and its pixels. Name the CPU (printed first) and the
kernels' path (MIPWARP_KERNELS) with the figures.
"""

import argparse
import json
import os
import platform
import sys
import time

import cv2
import numpy as np

import mipwarp

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "quality"))
import methods as quality_methods  # noqa: E402
import scenes as quality_scenes  # noqa: E402


def cpu_medians(calls, reps):
    """label -> median CPU seconds of calls[label](), after one warm-up call of each (methods.median_times)."""
    for call in calls.values():
        call()
    return quality_methods.median_times(calls, reps)


def pyrdown_chain(image, levels):
    """cv2.pyrDown down to the Mipmap's last level (pyrDown rounds sizes up, as the Mipmap does)."""
    out = image
    for _ in range(levels - 1):
        out = cv2.pyrDown(out)
    return out


def texture(shape, dtype, seed=1):
    """Blurred noise: the bench's textures, of any shape and type."""
    rng = np.random.default_rng(seed)
    noise = cv2.GaussianBlur(rng.random(shape, dtype=np.float32), (0, 0), 1.5)
    return noise if dtype == np.float32 else np.clip(noise * 255 + 0.5, 0, 255).astype(np.uint8)


def pyramid_rows(sizes, reps):
    rows = []
    for n in sizes:
        for name, shape, dtype in (("8UC3", (n, n, 3), np.uint8), ("32FC1", (n, n), np.float32)):
            image = texture(shape, dtype)
            # Mipmap copies a writable source (its levels stay those of the
            # pixels it was given) and shares a read-only one: the build alone.
            shared = image.copy()
            shared.setflags(write=False)
            levels = mipwarp.Mipmap(image).levels
            t = cpu_medians({"mipmap": lambda: mipwarp.Mipmap(shared),
                             "mipmap_copied": lambda: mipwarp.Mipmap(image),
                             "pyrDown": lambda: pyrdown_chain(image, levels)}, reps)
            rows.append({"kind": "pyramid", "size": n, "type": name, "levels": levels,
                         "mipmap_ms": 1e3 * t["mipmap"], "mipmap_copied_ms": 1e3 * t["mipmap_copied"],
                         "pyrdown_ms": 1e3 * t["pyrDown"], "ratio": t["mipmap"] / t["pyrDown"],
                         "copied_ratio": t["mipmap_copied"] / t["pyrDown"]})
    return rows


def trilinear_rows(reps):
    rows = []
    for scene in quality_scenes.make_scenes():
        if not scene.minifies:
            continue
        for name in ("32FC1", "8UC3"):
            src = scene.texture if name == "32FC1" else \
                np.repeat((scene.texture[..., None] * 255 + 0.5).astype(np.uint8), 3, axis=2)
            pyramid = mipwarp.Mipmap(src)
            args = dict(M=scene.M, dsize=scene.dsize, flags=cv2.INTER_LINEAR, borderMode=scene.border, borderValue=0)
            t = cpu_medians({
                "linear": lambda: cv2.warpPerspective(src, **args),
                "oneshot": lambda: mipwarp.warpPerspective(src, filter=mipwarp.FILTER_TRILINEAR, **args),
                "prebuilt": lambda: mipwarp.warpPerspective(pyramid, filter=mipwarp.FILTER_TRILINEAR, **args),
                "mipmap": lambda: mipwarp.Mipmap(src),
            }, reps)
            rows.append({"kind": "trilinear", "scene": scene.name, "type": name,
                         "source": f"{src.shape[1]}x{src.shape[0]}", "dsize": f"{scene.dsize[0]}x{scene.dsize[1]}",
                         **{f"{k}_ms": 1e3 * v for k, v in t.items()},
                         "ratio": t["oneshot"] / t["linear"], "prebuilt_ratio": t["prebuilt"] / t["linear"],
                         "mipmap_ratio": t["mipmap"] / t["linear"]})
    return rows


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            info = f.read()
        model = next(line.split(":", 1)[1].strip() for line in info.splitlines() if line.startswith("model name"))
        flags = [f for f in ("avx2", "avx512f") if f" {f}" in info]
        return f"{model} ({', '.join(flags)})"
    except (OSError, StopIteration):
        return platform.processor()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=21)
    ap.add_argument("--sizes", default="256,512,1024,4096", help="square sides of the pyramid rows")
    ap.add_argument("--skip", default="", help="'pyramid' or 'trilinear' to leave that part out")
    ap.add_argument("--json", default=None, help="also write the rows here")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    mipwarp.setNumThreads(1)
    print(f"# {cpu_name()}; cv2 {cv2.__version__}; MIPWARP_KERNELS={os.environ.get('MIPWARP_KERNELS', '(not set)')}")
    rows = []
    if args.skip != "pyramid":
        rows += pyramid_rows([int(s) for s in args.sizes.split(",") if s], args.reps)
        print("| size | type | levels | pyrDown chain ms | Mipmap ms (read-only source) | ratio "
              "| Mipmap ms (writable source, copied) | ratio |")
        print("|---|---|---|---|---|---|---|---|")
        for r in rows:
            print(f"| {r['size']}^2 | {r['type']} | {r['levels']} | {r['pyrdown_ms']:.3f} | {r['mipmap_ms']:.3f} "
                  f"| {r['ratio']:.2f}x | {r['mipmap_copied_ms']:.3f} | {r['copied_ratio']:.2f}x |")
    if args.skip != "trilinear":
        tri = trilinear_rows(args.reps)
        rows += tri
        print("| scene | type | source -> dsize | INTER_LINEAR ms | TRILINEAR one-shot ms | ratio "
              "| prebuilt Mipmap ms | ratio | Mipmap alone ms | / INTER_LINEAR |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for r in tri:
            print(f"| {r['scene']} | {r['type']} | {r['source']} -> {r['dsize']} | {r['linear_ms']:.3f} "
                  f"| {r['oneshot_ms']:.3f} | {r['ratio']:.2f}x | {r['prebuilt_ms']:.3f} | {r['prebuilt_ratio']:.2f}x "
                  f"| {r['mipmap_ms']:.3f} | {r['mipmap_ratio']:.2f}x |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
