"""Each border mode's cost against BORDER_CONSTANT's, one thread, one process.

    python3 bench/bench_borders.py [--repeats 41]

256x256 RGB uint8 (the bench's natural texture, three shifted channels):
a rotation by 30 degrees at 0.7 into 256x256 (the issue's scene, whose
corners map outside the source), the same into 120x120 (every pixel maps
inside), and a shear of 10 degrees at 0.55; the default filter and
FILTER_TRILINEAR; one-shot calls (the pyramid included). Runs interleave
the modes, and each ratio is the median of the per-round ratios to
BORDER_CONSTANT; pip's cv2 INTER_LINEAR beside them for scale.
"""
import argparse
import os
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "quality"))
import mipwarp  # noqa: E402
from scenes import natural  # noqa: E402

MODES = [("CONSTANT", cv2.BORDER_CONSTANT), ("REPLICATE", cv2.BORDER_REPLICATE), ("REFLECT", cv2.BORDER_REFLECT),
         ("REFLECT_101", cv2.BORDER_REFLECT_101), ("WRAP", cv2.BORDER_WRAP)]


def photo(size=256):
    t = natural(size)
    rgb = np.dstack([t, np.roll(t, 37, axis=0), np.roll(t, 71, axis=1)])
    return (rgb * 255).astype(np.uint8)


def scenes(size=256):
    c = (size - 1) / 2
    rotation = cv2.getRotationMatrix2D((c, c), 30, 0.7)
    inner = rotation.copy()
    inner[:, 2] += (120 - 1) / 2 - c
    shear = np.array([[0.55, 0.55 * np.tan(np.deg2rad(10)), 0], [0, 0.55, 0]])
    shear[:, 2] = c * 0.55 - shear[:, :2] @ [c, c]
    return [("rotation 0.7", rotation, (size, size)), ("rotation 0.7 inside", inner, (120, 120)),
            ("shear 0.55", shear, (int(size * 0.55) + 40, int(size * 0.55) + 10))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=41)
    args = ap.parse_args()
    cv2.setNumThreads(1)
    mipwarp.setNumThreads(1)
    src = photo()
    print(f"mipwarp {mipwarp.__file__}; kernels {os.environ.get('MIPWARP_KERNELS', 'best')}")
    for name, M, dsize in scenes():
        for fname, filt in [("default", mipwarp.FILTER_GAUSSIAN), ("trilinear", mipwarp.FILTER_TRILINEAR)]:
            times = {m: [] for m, _ in MODES}
            linear = []
            for _ in range(args.repeats):
                for mname, mode in MODES:
                    t0 = time.perf_counter()
                    mipwarp.warpAffine(src, M, dsize, flags=cv2.INTER_LINEAR, borderMode=mode, filter=filt)
                    times[mname].append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                cv2.warpAffine(src, M, dsize, flags=cv2.INTER_LINEAR)
                linear.append(time.perf_counter() - t0)
            base = np.array(times["CONSTANT"])
            cells = [f"CONSTANT {np.median(base) * 1e3:.3f} ms"]
            for mname, _ in MODES[1:]:
                t = np.array(times[mname])
                cells.append(f"{mname} {np.median(t) * 1e3:.3f} ms ({np.median(t / base):.2f}x)")
            print(f"{name:22s} {fname:9s} " + ", ".join(cells) + f"; cv2 INTER_LINEAR {np.median(linear) * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
