"""The default filter from phase tables (affine maps, 8-bit) against pip's cv2
and against the exact filter, in one Python process, one thread each.

    python3 bench/bench_tables.py [--reps 15] [--quality-only | --time-only]

Time: 256x256 RGB uint8 (bench/quality's natural image, a seed per channel), one-shot
calls (the
pyramid built in the call), BORDER_CONSTANT: rotations by 17 degrees at s =
0.5 ... 0.98 and shears of 10 degrees at 0.6 and 0.9; per case the median CPU
time of --reps interleaved rounds of cv2 INTER_LINEAR, cv2 INTER_CUBIC and
the default (tables), and the ratios; then the same in a child process under
MIPWARP_FILTER=EXACT (read once per process), the exact filter with its own
cv2 anchor. Quality: the tables' RMS and largest difference (levels) from the
exact filter (the child's outputs) on 8-bit copies of bench/quality's affine
scenes (its other scenes are homographies, which the tables leave to the
exact filter) and on the augmentation shapes, the hand-over band included
(both blend into cv2's pixels there); issue 30's bound is 0.25 RMS and 2 at
most. Name the CPU (printed) and the kernels' build (MIPWARP_KERNELS) with
the figures.
"""

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile

import cv2
import numpy as np

import mipwarp

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "quality"))
from bench_regimes import _about, cpu_rounds  # noqa: E402
import scenes  # noqa: E402


def sheared(size, deg, scale):
    """Source -> destination: a shear by `deg` and a shrink by `scale` about the centre."""
    c = (size - 1) / 2
    A = np.array([[1.0, np.tan(np.radians(deg))], [0.0, 1.0]]) * scale
    return np.hstack([A, (np.array([c, c]) - A @ [c, c])[:, None]])


def shapes(size):
    """The timed cases: name -> 2x3 source-to-destination matrix."""
    out = {f"rotate s={s}": _about(size, 17.0, s) for s in (0.5, 0.6, 0.7, 0.8, 0.9, 0.98)}
    out.update({f"shear10 s={s}": sheared(size, 10.0, s) for s in (0.6, 0.9)})
    return out


def augmentations(size, count=24):
    """Augmentation shapes: similarities at 0.5-0.99 and shears, as albumentations draws them."""
    rng = np.random.default_rng(30)
    out = [_about(size, rng.uniform(-45, 45), rng.uniform(0.5, 0.99)) for _ in range(count)]
    out += [sheared(size, rng.uniform(-10, 10), rng.uniform(0.5, 0.99)) for _ in range(count // 2)]
    return out


def difference(a, b):
    d = a.astype(np.float64) - b
    return float(np.sqrt(np.mean(d * d))), float(np.abs(d).max())


def eight_bit(img):
    return np.round(np.clip(img, 0, 1) * 255).astype(np.uint8)


def photo(size=256):
    """bench/quality's natural image as 8-bit RGB, a channel per seed."""
    return np.dstack([eight_bit(scenes.natural(size, seed=s)) for s in (2, 3, 4)])


def outputs():
    """The quality cases' outputs of the default filter: (label, array) in a fixed order."""
    out = []
    for sc in scenes.make_scenes():
        M = np.asarray(sc.M, np.float64)
        if np.allclose(M[2], [0, 0, 1]):
            out.append((sc.name, mipwarp.warpAffine(eight_bit(sc.texture), M[:2], sc.dsize, borderMode=sc.border)))
    img = photo()
    for border in (cv2.BORDER_CONSTANT, cv2.BORDER_REFLECT_101):
        for M in augmentations(256):
            s = float(np.sqrt(abs(np.linalg.det(M[:, :2]))))
            out.append((f"scale {s:.3f} border {border}", mipwarp.warpAffine(img, M, (256, 256), borderMode=border)))
    return out


def exact_child(*args):
    """This script again with MIPWARP_FILTER=EXACT: the exact filter at every pixel."""
    env = dict(os.environ, MIPWARP_FILTER="EXACT")
    return subprocess.run([sys.executable, os.path.abspath(__file__), *args], env=env, check=True,
                          capture_output=True, text=True).stdout


def quality():
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "exact.npz")
        exact_child("--save-outputs", path)
        exact = np.load(path)
        print(f"{'case':28} {'rms':>6} {'max':>4}")
        worst = (0.0, 0.0)
        for i, (label, ours) in enumerate(outputs()):
            rms, mx = difference(ours, exact[f"a{i}"])
            worst = max(worst[0], rms), max(worst[1], mx)
            print(f"{label:28} {rms:6.3f} {mx:4.0f}")
    print(f"worst: {worst[0]:.3f} RMS, {worst[1]:.0f} at most")


def timing(reps):
    img = photo()
    which = "exact" if os.environ.get("MIPWARP_FILTER", "").upper() == "EXACT" else "tables"
    print(f"{'case':16} {'linear ms':>9} {'cubic ms':>9} {which + ' ms':>9} {'/linear':>8} {'/cubic':>7}")
    for name, M in shapes(256).items():
        def cv(flag):
            return lambda: cv2.warpAffine(img, M, (256, 256), flags=flag)

        def mw():
            return mipwarp.warpAffine(img, M, (256, 256))

        t = cpu_rounds([cv(cv2.INTER_LINEAR), cv(cv2.INTER_CUBIC), mw], reps)
        lin, cub, ours = (statistics.median(x) * 1e3 for x in t)
        print(f"{name:16} {lin:9.3f} {cub:9.3f} {ours:9.3f} {ours / lin:8.2f} {ours / cub:7.2f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--quality-only", action="store_true")
    ap.add_argument("--time-only", action="store_true")
    ap.add_argument("--save-outputs", metavar="NPZ", help=argparse.SUPPRESS)  # the exact child's
    args = ap.parse_args()
    cv2.setNumThreads(1)
    mipwarp.setNumThreads(1)
    if args.save_outputs:
        return np.savez(args.save_outputs, **{f"a{i}": a for i, (_, a) in enumerate(outputs())})
    cpu = open("/proc/cpuinfo").read().split("model name")[1].split(":")[1].splitlines()[0].strip()
    print(f"# CPU: {platform.machine()}; {cpu}; cv2 {cv2.__version__}; "
          f"MIPWARP_KERNELS={os.environ.get('MIPWARP_KERNELS', '(best)')}")
    if not args.time_only:
        quality()
    if not args.quality_only:
        timing(args.reps)
        if "MIPWARP_FILTER" not in os.environ:
            print(exact_child("--time-only", "--reps", str(args.reps)), end="")


if __name__ == "__main__":
    main()
