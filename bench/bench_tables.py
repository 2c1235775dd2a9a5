"""The default filter from phase tables (affine maps, 8-bit) against pip's cv2
and against the exact filter, in one Python process, one thread each.

    python3 bench/bench_tables.py [--reps 15] [--quality-only | --time-only]

Time: 256x256 RGB uint8 (bench/quality's natural image, a seed per channel), one-shot
calls (the
pyramid built in the call), BORDER_CONSTANT: rotations by 17 degrees at s =
0.5 ... 0.98 and shears of 10 degrees at 0.6 and 0.9; per case the median CPU
time of --reps interleaved rounds of cv2 INTER_LINEAR, cv2 INTER_CUBIC, the
default (tables) and the exact filter (MIPWARP_FILTER=EXACT), and the ratios.
Quality: the tables' RMS and largest difference (levels) from the exact filter
on 8-bit copies of bench/quality's affine scenes (its other scenes are
homographies, which the tables leave to the exact filter) and on the
augmentation shapes; issue 30's bound is 0.25 RMS and 2 at most. In the
hand-over band (footprint sides below 1.25) the tables' partner is OpenCV's
bilinear, not the exact filter's: there the oracle is the exact filter with
that partner (band_oracle), on the pixels whose footprints lie inside. Name the
CPU (printed) and the kernels' build (MIPWARP_KERNELS) with the figures.
"""

import argparse
import os
import platform
import statistics
import sys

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


def exact(fn):
    """fn() under MIPWARP_FILTER=EXACT: the exact filter at every pixel."""
    os.environ["MIPWARP_FILTER"] = "EXACT"
    try:
        return fn()
    finally:
        del os.environ["MIPWARP_FILTER"]


def difference(a, b):
    d = a.astype(np.float64) - b
    return float(np.sqrt(np.mean(d * d))), float(np.abs(d).max())


def eight_bit(img):
    return np.round(np.clip(img, 0, 1) * 255).astype(np.uint8)


def photo(size=256):
    """bench/quality's natural image as 8-bit RGB, a channel per seed."""
    return np.dstack([eight_bit(scenes.natural(size, seed=s)) for s in (2, 3, 4)])


def side_of(M):
    """The footprint's side in source texels: sqrt of the destination-to-source map's determinant."""
    return float(np.sqrt(abs(np.linalg.det(np.linalg.inv(np.vstack([M, [0, 0, 1]]))[:2, :2]))))


def band_oracle(img, M, dsize):
    """The default filter in the hand-over band with OpenCV's bilinear as the
    partner, in float, rounded: the exact filter on a float copy (whose
    partner is mipwarp's own bilinear) with that partner's share moved to
    cv2's warpAffine of the float copy (on its 1/32 grid)."""
    f = img.astype(np.float32)
    t = (side_of(M) - 1) / 0.25
    exact_f = mipwarp.warpAffine(f, M, dsize)
    cv_bilinear = cv2.warpAffine(f, M, dsize, flags=cv2.INTER_LINEAR)
    A = np.linalg.inv(np.vstack([M, [0, 0, 1]]))
    X, Y = np.meshgrid(np.arange(dsize[0]), np.arange(dsize[1]))
    u, v = A[0, 0] * X + A[0, 1] * Y + A[0, 2], A[1, 0] * X + A[1, 1] * Y + A[1, 2]
    i, j = np.floor(u).astype(int), np.floor(v).astype(int)
    inside = (i >= 3) & (j >= 3) & (i < img.shape[1] - 4) & (j < img.shape[0] - 4)
    i, j = np.clip(i, 0, img.shape[1] - 2), np.clip(j, 0, img.shape[0] - 2)
    a, b = (u - i)[..., None], (v - j)[..., None]
    own = ((1 - b) * ((1 - a) * f[j, i] + a * f[j, i + 1]) + b * ((1 - a) * f[j + 1, i] + a * f[j + 1, i + 1]))
    oracle = np.clip(np.round(exact_f + (1 - t) * (cv_bilinear - own)), 0, 255)
    return oracle, inside


def quality():
    print(f"{'scene':28} {'rms':>6} {'max':>4}")
    worst = (0.0, 0.0)
    for sc in scenes.make_scenes():
        M = np.asarray(sc.M, np.float64)
        if not np.allclose(M[2], [0, 0, 1]):
            continue
        src = eight_bit(sc.texture)
        warp = lambda: mipwarp.warpAffine(src, M[:2], sc.dsize, borderMode=sc.border)  # noqa: E731
        rms, mx = difference(warp(), exact(warp))
        worst = max(worst[0], rms), max(worst[1], mx)
        print(f"{sc.name:28} {rms:6.3f} {mx:4.0f}")
    img = photo()
    for border in (cv2.BORDER_CONSTANT, cv2.BORDER_REFLECT_101):
        for M in augmentations(256):
            warp = lambda: mipwarp.warpAffine(img, M, (256, 256), borderMode=border)  # noqa: E731
            rms, mx = difference(warp(), exact(warp))
            if side_of(M) < 1.25:
                # The band: against the exact filter with OpenCV's bilinear as the partner, inside.
                oracle, inside = band_oracle(img, M, (256, 256))
                rms, mx = difference(warp()[inside], oracle[inside])
            worst = max(worst[0], rms), max(worst[1], mx)
            print(f"{'side %.3f border %d' % (side_of(M), border):28} {rms:6.3f} {mx:4.0f}")
    print(f"worst: {worst[0]:.3f} RMS, {worst[1]:.0f} at most")


def timing(reps):
    img = photo()
    print(f"{'case':16} {'linear ms':>9} {'cubic ms':>9} {'tables ms':>9} {'exact ms':>9} "
          f"{'/linear':>8} {'/cubic':>7} {'exact/cubic':>11}")
    for name, M in shapes(256).items():
        def cv(flag):
            return lambda: cv2.warpAffine(img, M, (256, 256), flags=flag)

        def mw():
            return mipwarp.warpAffine(img, M, (256, 256))

        t = cpu_rounds([cv(cv2.INTER_LINEAR), cv(cv2.INTER_CUBIC), mw, lambda: exact(mw)], reps)
        lin, cub, tab, ex = (statistics.median(x) * 1e3 for x in t)
        print(f"{name:16} {lin:9.3f} {cub:9.3f} {tab:9.3f} {ex:9.3f} {tab / lin:8.2f} {tab / cub:7.2f} "
              f"{ex / cub:11.2f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--quality-only", action="store_true")
    ap.add_argument("--time-only", action="store_true")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    mipwarp.setNumThreads(1)
    cpu = open("/proc/cpuinfo").read().split("model name")[1].split(":")[1].splitlines()[0].strip()
    print(f"# CPU: {platform.machine()}; {cpu}; cv2 {cv2.__version__}; "
          f"MIPWARP_KERNELS={os.environ.get('MIPWARP_KERNELS', '(best)')}")
    if not args.time_only:
        quality()
    if not args.quality_only:
        timing(args.reps)


if __name__ == "__main__":
    main()
