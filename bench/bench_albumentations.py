"""albumentations' geometric transforms on cv2's warps and on mipwarp's, one thread, per image.

    pip install albumentations==2.0.8
    python3 bench/bench_albumentations.py [--repeats 200] [--size 256]

Each transform runs on a size x size RGB uint8 image as a user would call it,
transform(image=...), with cv2.warpAffine and cv2.warpPerspective pointing at
cv2's own functions or at mipwarp's: albumentations looks them up on the cv2
module at each call, so setting the module's attributes swaps them (the idea
of tests/clients/mipwarp_cv2.py). Both run on one thread (cv2.setNumThreads(1),
mipwarp.setNumThreads(1)) in this process, interleaved: each round seeds the
transform alike for both, then calls one and the other, cv2 first on even
rounds and mipwarp first on odd ones. Times are the process's CPU time
(time.process_time), which the waits for a core on a shared machine do not
inflate, as they do the wall time. Printed per transform: the median time
of the whole call, mipwarp's over cv2's, the issue's target for that ratio
(issue 25), the median time of the warps alone and their ratio, and the
largest difference between the two outputs' pixels. Both backends must be
handed the same matrices in every round (the run stops otherwise).
"""
import argparse
import platform
import time

import albumentations as A
import cv2
import numpy as np

import mipwarp

WARPS = ("warpAffine", "warpPerspective")
BACKENDS = {"cv2": {name: getattr(cv2, name) for name in WARPS},
            "mipwarp": {name: getattr(mipwarp, name) for name in WARPS}}
# (label, transform, target for mipwarp / cv2): <= 1.5x rotations and perspectives,
# <= 2x the hand-over band (scale 0.9-1.1), <= 3x the shrinks.
TRANSFORMS = [
    ("Affine(rotate=(-30, 30))", A.Affine(rotate=(-30, 30), p=1), 1.5),
    ("Affine(scale=(0.9, 1.1), shear=(-10, 10))", A.Affine(scale=(0.9, 1.1), shear=(-10, 10), p=1), 2.0),
    ("Perspective(scale=(0.05, 0.1))", A.Perspective(scale=(0.05, 0.1), p=1), 1.5),
    ("SafeRotate(limit=45)", A.SafeRotate(limit=45, p=1), 1.5),
    ("Affine(scale=(0.5, 0.9))", A.Affine(scale=(0.5, 0.9), p=1), 3.0),
]


class Clock:
    """Seconds spent inside the warps, and the matrices they were given, since the last reset."""

    def __init__(self):
        self.reset()

    def reset(self):
        self.seconds = 0.0
        self.matrices = []

    def timed(self, function):
        def call(src, M, *args, **kwargs):
            self.matrices.append(np.array(M, np.float64))
            t0 = time.process_time()
            try:
                return function(src, M, *args, **kwargs)
            finally:
                self.seconds += time.process_time() - t0
        return call


def use(backend, clock):
    """Points cv2's warp names at the backend's functions, timed by clock."""
    for name, function in BACKENDS[backend].items():
        setattr(cv2, name, clock.timed(function))


def measure(transform, image, repeats, warmup):
    """Per backend: the whole call's seconds and its warps' seconds, every measured round; and the
    largest |difference| between the outputs."""
    clock = Clock()
    total = {b: [] for b in BACKENDS}
    warps = {b: [] for b in BACKENDS}
    largest = 0
    for r in range(warmup + repeats):
        outputs, matrices = {}, {}
        for backend in (list(BACKENDS) if r % 2 == 0 else list(BACKENDS)[::-1]):
            use(backend, clock)
            transform.set_random_seed(r)
            clock.reset()
            t0 = time.process_time()
            outputs[backend] = transform(image=image)["image"]
            elapsed = time.process_time() - t0
            matrices[backend] = clock.matrices
            if r >= warmup:
                total[backend].append(elapsed)
                warps[backend].append(clock.seconds)
        first, second = matrices.values()
        assert len(first) == len(second) and all(np.array_equal(m, n) for m, n in zip(first, second)), \
            f"round {r}: the backends were handed different matrices"
        a, b = (outputs[k].astype(np.int16) for k in BACKENDS)
        largest = max(largest, int(np.abs(a - b).max()))
    use("cv2", Clock())
    return total, warps, largest


def cpu():
    with open("/proc/cpuinfo") as f:
        return next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")),
                    platform.processor())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=200, help="measured rounds per transform")
    ap.add_argument("--warmup", type=int, default=10, help="rounds run first and not measured")
    ap.add_argument("--size", type=int, default=256, help="the image's side")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    mipwarp.setNumThreads(1)
    # Texture-like content: noise smoothed a little, so that no output is flat.
    image = cv2.GaussianBlur(np.random.default_rng(0).integers(0, 256, (args.size, args.size, 3), np.uint8), (5, 5), 1)
    print(f"albumentations {A.__version__}, cv2 {cv2.__version__}, mipwarp {mipwarp.__version__} "
          f"({mipwarp.__file__}); {cpu()}; one thread; {args.size}x{args.size} RGB uint8, "
          f"medians of {args.repeats} interleaved rounds\n")
    print("| transform | cv2 ms | mipwarp ms | ratio | target | met | warps alone: cv2 ms "
          "| mipwarp ms | ratio | max \\|difference\\| |")
    print("|---" * 10 + "|")
    for label, transform, target in TRANSFORMS:
        total, warps, largest = measure(transform, image, args.repeats, args.warmup)
        cv, mw = (np.median(total[b]) for b in BACKENDS)
        cv_warps, mw_warps = (np.median(warps[b]) for b in BACKENDS)
        print(f"| `{label}` | {cv * 1e3:.3f} | {mw * 1e3:.3f} | {mw / cv:.2f}x | <= {target:g}x | "
              f"{'yes' if mw / cv <= target else 'no'} | {cv_warps * 1e3:.3f} | {mw_warps * 1e3:.3f} | "
              f"{mw_warps / cv_warps:.2f}x | {largest} |", flush=True)


if __name__ == "__main__":
    main()
