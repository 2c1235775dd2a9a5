"""mipwarp against the same cv2 call where users warp: the no-filter regime
(magnification, rotations at 1:1, identity, outputs mostly or wholly outside
the source), the hand-over band and mild shrinks, every interpolation flag.

    python3 bench/bench_regimes.py [--cases rotate,magnify2,...] [--flags linear,cubic,...]
                                   [--size 224] [--count 100] [--reps 7] [--json out.json]

One thread for both (cv2.setNumThreads, mipwarp.setNumThreads), one process.
Each case warps --count matrices of a fixed seed in one timed round; the two
libraries run interleaved, one round each, --reps rounds, and the ratio is
of the medians. Prints one row per (case, flag): the CPU seconds per warp of
each and mipwarp / cv2. The figures are a shared machine's: name the CPU
(printed first) and the kernels' path (MIPWARP_KERNELS) with them.
"""

import argparse
import json
import platform
import statistics
import time

import cv2
import numpy as np

import mipwarp

FLAGS = {"nearest": cv2.INTER_NEAREST, "linear": cv2.INTER_LINEAR, "cubic": cv2.INTER_CUBIC,
         "lanczos4": cv2.INTER_LANCZOS4}


def _about(size, angle, scale, rng_shift=(0.0, 0.0)):
    """The 2x3 map that turns by `angle` degrees and scales by `scale` about the centre."""
    m = cv2.getRotationMatrix2D(((size - 1) / 2, (size - 1) / 2), angle, scale)
    m[:, 2] += rng_shift
    return m


def _jittered(size, jitter, rng):
    """A perspective that moves each corner of the image by up to `jitter` of its side (albumentations' Perspective)."""
    corners = np.float32([[0, 0], [size - 1, 0], [size - 1, size - 1], [0, size - 1]])
    moved = corners + rng.uniform(-jitter, jitter, (4, 2)).astype(np.float32) * size
    return cv2.getPerspectiveTransform(corners, moved)


def cases(size, count):
    """name -> (source shape, dsize, [matrices]); 2x3 matrices warp with warpAffine."""
    rng = np.random.default_rng(2026)
    s = size
    return {
        "magnify2": ((s, s), (s, s), [_about(s, rng.uniform(-30, 30), 2.0) for _ in range(count)]),
        "rotate": ((s, s), (s, s), [_about(s, rng.uniform(-45, 45), 1.0) for _ in range(count)]),
        "perspective5-10": ((s, s), (s, s), [_jittered(s, rng.uniform(0.05, 0.10), rng) for _ in range(count)]),
        "scale0.95": ((s, s), (s, s), [_about(s, rng.uniform(-10, 10), 0.95) for _ in range(count)]),
        "scale0.8": ((s, s), (s, s), [_about(s, rng.uniform(-10, 10), 0.8) for _ in range(count)]),
        "scale0.5": ((s, s), (s, s), [_about(s, rng.uniform(-10, 10), 0.5) for _ in range(count)]),
        "identity-page": ((1100, 850), (850, 1100), [np.eye(3)] * max(1, count // 20)),
        "border-3000": ((100, 100), (3000, 3000), [np.diag([30.0, 30.0, 1.0])] * max(1, count // 50)),
        "misses-source": ((1000, 1000), (1000, 1000),
                          [np.array([[1.0, 0, 5000], [0, 1, 0], [0, 0, 1]])] * max(1, count // 20)),
    }


def cpu_rounds(warps, reps):
    """CPU seconds of each round of each warp function, interleaved round by round."""
    times = [[] for _ in warps]
    for w in warps:  # warm-up
        w()
    for _ in range(reps):
        for i, w in enumerate(warps):
            t0 = time.process_time()
            w()
            times[i].append(time.process_time() - t0)
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default=None, help="comma-separated names (default: all)")
    ap.add_argument("--flags", default="nearest,linear,cubic,lanczos4")
    ap.add_argument("--size", type=int, default=224)
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    cv2.setNumThreads(1)
    mipwarp.setNumThreads(1)
    print(f"# CPU: {platform.processor() or platform.machine()}; "
          f"{open('/proc/cpuinfo').read().split('model name')[1].split(':')[1].splitlines()[0].strip()}")
    rng = np.random.default_rng(7)
    table = cases(args.size, args.count)
    names = args.cases.split(",") if args.cases else list(table)
    rows = []
    print(f"{'case':18} {'flag':9} {'cv2 ms':>9} {'mipwarp ms':>11} {'ratio':>7}")
    for name in names:
        shape, dsize, matrices = table[name]
        img = rng.integers(0, 256, shape + (3,), dtype=np.uint8)
        for flag in args.flags.split(","):
            def run(lib, flag=FLAGS[flag]):
                def go():
                    for m in matrices:
                        warp = lib.warpAffine if m.shape[0] == 2 else lib.warpPerspective
                        warp(img, m, dsize, flags=flag, borderMode=cv2.BORDER_CONSTANT)
                return go
            t_cv2, t_mw = cpu_rounds([run(cv2), run(mipwarp)], args.reps)
            a, b = statistics.median(t_cv2) / len(matrices), statistics.median(t_mw) / len(matrices)
            rows.append({"case": name, "flag": flag, "cv2_s": a, "mipwarp_s": b, "ratio": b / a})
            print(f"{name:18} {flag:9} {a * 1e3:9.3f} {b * 1e3:11.3f} {b / a:7.2f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
