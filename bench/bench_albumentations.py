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
import functools
import platform
import time

import albumentations as A
import cv2
import numpy as np

import mipwarp

WARPS = ("warpAffine", "warpPerspective")
REFLECT = dict(border_mode=cv2.BORDER_REFLECT_101)
#: The footprint filters beside cv2: the default, and the cheap filter (FILTER_PREFILTER).
FILTERS = {"mipwarp": {}, "mipwarp cheap": {"filter": mipwarp.FILTER_PREFILTER}}
BACKENDS = {"cv2": {name: getattr(cv2, name) for name in WARPS},
            **{label: {name: functools.partial(getattr(mipwarp, name), **params) for name in WARPS}
               for label, params in FILTERS.items()}}
# (label, transform, targets for mipwarp / cv2: the default's, the cheap filter's), issue 30:
# <= 1.5x the rotations and perspectives, <= 4x (cheap: 2x) the shrinking transforms.
SHRINKS = [("Affine(scale=(0.5, 0.9))", dict(scale=(0.5, 0.9))),
           ("Affine(scale=(0.9, 1.1), shear=(-10, 10))", dict(scale=(0.9, 1.1), shear=(-10, 10)))]
TRANSFORMS = [
    ("Affine(rotate=(-30, 30))", A.Affine(rotate=(-30, 30), p=1), (1.5, 1.5)),
    ("Perspective(scale=(0.05, 0.1))", A.Perspective(scale=(0.05, 0.1), p=1), (1.5, 1.5)),
    *[(label, A.Affine(**kw, p=1), (4.0, 2.0)) for label, kw in SHRINKS],
    *[(label[:-1] + ", border_mode=REFLECT_101)", A.Affine(**kw, **REFLECT, p=1), (4.0, 2.0)) for label, kw in SHRINKS],
    ("SafeRotate(limit=45)", A.SafeRotate(limit=45, p=1), (4.0, 2.0)),
    ("SafeRotate(limit=45, border_mode=REFLECT_101)", A.SafeRotate(limit=45, **REFLECT, p=1), (4.0, 2.0)),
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
    largest = {}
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
        first = matrices["cv2"]
        for backend, given in matrices.items():
            assert len(first) == len(given) and all(np.array_equal(m, n) for m, n in zip(first, given)), \
                f"round {r}: {backend} was handed other matrices than cv2"
            largest[backend] = max(largest.get(backend, 0),
                                   int(np.abs(outputs[backend].astype(np.int16) - outputs["cv2"]).max()))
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
    print("| transform | backend | ms | ratio to cv2 | target | met | warps alone ms | ratio | max \\|difference\\| |")
    print("|---" * 9 + "|")
    for label, transform, targets in TRANSFORMS:
        total, warps, largest = measure(transform, image, args.repeats, args.warmup)
        cv, cv_warps = np.median(total["cv2"]), np.median(warps["cv2"])
        print(f"| `{label}` | cv2 | {cv * 1e3:.3f} | | | | {cv_warps * 1e3:.3f} | | |")
        for backend, target in zip(FILTERS, targets):
            mw, mw_warps = np.median(total[backend]), np.median(warps[backend])
            print(f"| | {backend} | {mw * 1e3:.3f} | {mw / cv:.2f}x | <= {target:g}x | "
                  f"{'yes' if mw / cv <= target else 'no'} | {mw_warps * 1e3:.3f} | {mw_warps / cv_warps:.2f}x | "
                  f"{largest[backend]} |", flush=True)


if __name__ == "__main__":
    main()
