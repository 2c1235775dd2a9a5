"""FILTER_PREFILTER's Gaussian, fitted: for variances a (m^2 - 1)^p per axis
(m the footprint's extent along it, from the Jacobian at the destination's
centre, as WarpPlan::planPrefilter takes it), the PSNR gain over cv2's
INTER_LINEAR against the box reference on the augmentation set's cases
under BORDER_CONSTANT and BORDER_REFLECT_101, the blur and the warp done by
cv2 on level 0 as the filter does there. warp_plan.cpp's constants (a = 0.3,
p = 0.35) are this table's best mean gain (6.8 dB; every case but the 0.98
rotation, whose footprint is 1.02 texels, +3.7 dB or more); the recipe of
scikit-image and kornia is a = 0.25, p = 1 (3.9 dB).

    python3 bench/augmentation/fit_prefilter.py [--samples 8]
"""

import argparse
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run  # noqa: E402  (first: bench/quality, which it puts on the path, has a run.py too)
import cases as augmentation  # noqa: E402


def extents(case):
    """The footprint's squared extents along the source's axes at the destination's centre."""
    A = np.linalg.inv(case.M3)
    h = A @ np.array([(case.dsize[0] - 1) / 2, (case.dsize[1] - 1) / 2, 1.0])
    J = (A[:2, :2] - np.outer(h[:2] / h[2], A[2, :2])) / h[2]
    return (J ** 2).sum(axis=1)


def prefiltered(case, a, p):
    sigma = np.sqrt(a * np.maximum(0.0, extents(case) - 1) ** p)
    src = case.texture
    if sigma.max() > 0:
        rx, ry = (int(np.ceil(3 * s)) for s in sigma)
        extended = cv2.copyMakeBorder(src, ry, ry, rx, rx, case.border)
        src = cv2.GaussianBlur(extended, (2 * rx + 1, 2 * ry + 1), sigma[0], sigmaY=max(sigma[1], 1e-9))
        src = src[ry:ry + case.texture.shape[0], rx:rx + case.texture.shape[1]]
    return run.warp_call(case, src, case.M, case.dsize, flags=cv2.INTER_LINEAR)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=8)
    args = ap.parse_args()
    cv2.setNumThreads(1)
    cases = augmentation.make_cases(("constant", "reflect101"))
    refs = {c.key: run.box_reference(c, args.samples) for c in cases}
    linear = {c.key: run.psnr(refs[c.key], run.warp_call(c, c.texture, c.M, c.dsize, flags=cv2.INTER_LINEAR))
              for c in cases}
    print("a     p     min gain  mean gain  (dB over INTER_LINEAR, every case)")
    for a in (0.2, 0.25, 0.3, 0.35, 0.4):
        for p in (0.35, 0.5, 0.75, 1.0):
            gains = [run.psnr(refs[c.key], prefiltered(c, a, p)) - linear[c.key] for c in cases]
            print(f"{a:<5} {p:<5} {min(gains):8.2f}  {np.mean(gains):9.2f}", flush=True)


if __name__ == "__main__":
    main()
