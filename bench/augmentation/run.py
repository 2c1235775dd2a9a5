"""The augmentation set's quality and cost: mipwarp's filters beside pip's cv2
and the antialiasing recipes cv2 users write, one thread, one process.

    python3 bench/augmentation/run.py [--repeats 15] [--samples 16] [--quick]
                                      [--borders constant,reflect101] [--warps rotate0.7,...]
                                      [--out docs/augmentation.md] [--plot docs/images/augmentation.png]
                                      [--json out.json]

Each case (bench/augmentation/cases.py: a 256 x 256 RGB uint8 photo, a warp,
a border mode) is warped one-shot by every method (an image in, so any
pyramid is built in the call), interleaved: every round calls each method
once, starting one further along each round, and the time is the median of
the rounds' process CPU times (bench/quality/methods.py's median_times), so a
slow spell of a shared machine falls on all alike. Times are printed as
ratios to cv2's INTER_LINEAR of the same case. Quality is the PSNR (8-bit
peak) against the box reference: the bilinear source under the case's border
integrated over each pixel's unit square by samples^2 jittered samples
(bench/quality/reference.py), cached under ~/.cache/mipwarp/augmentation.

The verdicts printed at the end are issue 30's: the cheap filter 3 dB above
INTER_LINEAR at <= 3x its time; every cv2 recipe costing more than 1.5x
INTER_LINEAR matched or beaten in quality (55 dB and above counting as
equal) by a mipwarp filter no slower; each border mode's cost per filtered
pixel within 1.3x BORDER_CONSTANT's.
"""
import argparse
import hashlib
import json
import os
import platform
import sys

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "quality"))
import methods  # noqa: E402
import reference  # noqa: E402
from cases import BORDERS, make_cases, warps  # noqa: E402

import mipwarp  # noqa: E402

LINEAR = "cv2 INTER_LINEAR"
EQUAL_DB = 55.0  # above it, near 8-bit rounding's floor, quality counts as equal (issue 30)
CHEAP_TIME, CHEAP_GAIN_DB = 3.0, 3.0
RECIPE_COSTLY = 1.5
BORDER_RATIO = 1.3


def warp_call(case, src, M, dsize, lib=cv2, **kw):
    warp = lib.warpAffine if M.shape[0] == 2 else lib.warpPerspective
    return warp(src, M, dsize, borderMode=case.border, borderValue=0, **kw)


def minification(case):
    """sqrt |det J| of the destination -> source map at the destination's centre."""
    return methods.median_scale(case.M3, case.dsize)


def cv2_interpolation(flag):
    return lambda case: warp_call(case, case.texture, case.M, case.dsize, flags=flag)


def supersample(k):
    """cv2's recipe: INTER_LINEAR at k times the destination's size, then resize(INTER_AREA)."""
    scale = np.array([[k, 0, (k - 1) / 2], [0, k, (k - 1) / 2], [0, 0, 1.0]])

    def run(case):
        w, h = case.dsize
        M = (scale @ case.M3)[: case.M.shape[0]]
        big = warp_call(case, case.texture, M, (k * w, k * h), flags=cv2.INTER_LINEAR)
        return cv2.resize(big, (w, h), interpolation=cv2.INTER_AREA)
    return run


def gaussian_prefilter(case):
    """The scikit-image and kornia idiom: GaussianBlur with sigma = 0.5 sqrt(m^2 - 1),
    m the minification, then INTER_LINEAR."""
    m = minification(case)
    src = case.texture
    if m > 1:
        src = cv2.GaussianBlur(src, (0, 0), 0.5 * np.sqrt(m * m - 1), borderType=_blur_border(case.border))
    return warp_call(case, src, case.M, case.dsize, flags=cv2.INTER_LINEAR)


def _blur_border(border):
    # GaussianBlur takes no BORDER_WRAP; the reflection is the nearest it has.
    return cv2.BORDER_REFLECT_101 if border in (cv2.BORDER_WRAP, cv2.BORDER_CONSTANT) else border


def area_then_linear(case):
    """Resize the source by the minification with INTER_AREA, then warp the rest with INTER_LINEAR."""
    m = minification(case)
    if m <= 1:
        return warp_call(case, case.texture, case.M, case.dsize, flags=cv2.INTER_LINEAR)
    h, w = case.texture.shape[:2]
    sw, sh = max(1, round(w / m)), max(1, round(h / m))
    small = cv2.resize(case.texture, (sw, sh), interpolation=cv2.INTER_AREA)
    # Small pixel i is centred on source (i + 1/2) w / sw - 1/2.
    to_small = np.array([[sw / w, 0, 0.5 * sw / w - 0.5], [0, sh / h, 0.5 * sh / h - 0.5], [0, 0, 1]])
    M = (case.M3 @ np.linalg.inv(to_small))[: case.M.shape[0]]
    return warp_call(case, small, M, case.dsize, flags=cv2.INTER_LINEAR)


def ours(**params):
    return lambda case: warp_call(case, case.texture, case.M, case.dsize, lib=mipwarp, flags=cv2.INTER_LINEAR,
                                  **params)


def mipwarp_filters():
    """label -> params of every footprint filter this mipwarp has (a filter added since is found by name)."""
    names = sorted(n for n in dir(mipwarp) if n.startswith("FILTER_"))
    out = {"mipwarp default": {}}
    for n in names:
        if n != "FILTER_GAUSSIAN":
            out[f"mipwarp {n[len('FILTER_'):]}"] = {"filter": getattr(mipwarp, n)}
    return out


def method_list():
    out = {LINEAR: cv2_interpolation(cv2.INTER_LINEAR), "cv2 INTER_CUBIC": cv2_interpolation(cv2.INTER_CUBIC),
           "cv2 supersample 2x + INTER_AREA": supersample(2), "cv2 Gaussian prefilter + INTER_LINEAR":
           gaussian_prefilter, "cv2 INTER_AREA resize + INTER_LINEAR": area_then_linear}
    out.update({label: ours(**p) for label, p in mipwarp_filters().items()})
    return out


RECIPES = ("cv2 INTER_CUBIC", "cv2 supersample 2x + INTER_AREA", "cv2 Gaussian prefilter + INTER_LINEAR",
           "cv2 INTER_AREA resize + INTER_LINEAR")


def box_reference(case, samples):
    """The case's box reference, cached by everything it depends on."""
    digest = hashlib.sha1(case.texture.tobytes() + case.M3.tobytes() + repr((case.dsize, case.border, samples))
                          .encode()).hexdigest()[:16]
    cache = os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "mipwarp",
                         "augmentation")
    path = os.path.join(cache, f"{case.name}_{case.border_name}_{digest}.npy")
    if os.path.exists(path):
        return np.load(path)
    scene = type("Scene", (), dict(texture=case.texture.astype(np.float32), M=case.M3, dsize=case.dsize,
                                   border=case.border))
    ref = reference.render(scene, "box", samples)
    os.makedirs(cache, exist_ok=True)
    np.save(path, ref)
    return ref


def psnr(ref, img):
    mse = float(np.mean((ref.astype(np.float64) - img.astype(np.float64)) ** 2))
    return 10 * np.log10(255.0 ** 2 / max(mse, 1e-12))


def filtered_fraction(case):
    """The share of destination pixels whose centre maps inside the source:
    those BORDER_CONSTANT filters; the other modes filter every pixel."""
    w, h = case.dsize
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
    H = np.linalg.inv(case.M3)
    c = H[2, 0] * xs + H[2, 1] * ys + H[2, 2]
    u, v = (H[0, 0] * xs + H[0, 1] * ys + H[0, 2]) / c, (H[1, 0] * xs + H[1, 1] * ys + H[1, 2]) / c
    th, tw = case.texture.shape[:2]
    return float(np.mean((u >= -0.5) & (u <= tw - 0.5) & (v >= -0.5) & (v <= th - 0.5)))


def evaluate(cases, methods_, repeats, samples, inner):
    results = {}
    for case in cases:
        ref = box_reference(case, samples)
        calls = {label: (lambda f=f: [f(case) for _ in range(inner)]) for label, f in methods_.items()}
        seconds = methods.median_times(calls, repeats)
        row = {}
        for label, f in methods_.items():
            out = f(case)
            row[label] = dict(seconds=seconds[label] / inner, psnr=psnr(ref, out))
        for label in row:
            row[label]["ratio"] = row[label]["seconds"] / row[LINEAR]["seconds"]
        results[case.key] = dict(case=case.name, border=case.border_name, methods=row,
                                 filtered=filtered_fraction(case))
        print(f"{case.key:28s} " + "  ".join(f"{lab.split(' ', 1)[1][:14]}={r['psnr']:.1f}dB/{r['ratio']:.2f}x"
                                              for lab, r in row.items()), flush=True)
    return results


def verdicts(results):
    """Issue 30's checks on the measured results: lines of text, and the count of misses."""
    lines, misses = [], 0
    cheap = [m for m in next(iter(results.values()))["methods"] if m == "mipwarp PREFILTER"]
    for key, r in results.items():
        row = r["methods"]
        lin = row[LINEAR]
        for m in cheap:
            ok = row[m]["psnr"] >= lin["psnr"] + CHEAP_GAIN_DB and row[m]["ratio"] <= CHEAP_TIME
            misses += not ok
            if not ok:
                lines.append(f"cheap: {key}: {m} {row[m]['psnr']:.1f} dB at {row[m]['ratio']:.2f}x against "
                             f"INTER_LINEAR's {lin['psnr']:.1f} dB")
        for recipe in RECIPES:
            rr = row[recipe]
            if rr["ratio"] <= RECIPE_COSTLY:
                continue
            beaten = [m for m in row if m.startswith("mipwarp") and row[m]["seconds"] <= rr["seconds"]
                      and min(row[m]["psnr"], EQUAL_DB) >= min(rr["psnr"], EQUAL_DB)]
            misses += not beaten
            if not beaten:
                lines.append(f"frontier: {key}: {recipe} {rr['psnr']:.1f} dB at {rr['ratio']:.2f}x: "
                             "no mipwarp filter as good and no slower")
    for key, r in results.items():
        if r["border"] == "constant":
            continue
        base = results.get(f"{r['case']}/constant")
        if base is None:
            continue
        for m, v in r["methods"].items():
            if not m.startswith("mipwarp"):
                continue
            # Per filtered pixel: the other modes filter every pixel, BORDER_CONSTANT those inside.
            per_pixel = (v["seconds"] / 1.0) / (base["methods"][m]["seconds"] / max(base["filtered"], 1e-3))
            r.setdefault("border_ratio", {})[m] = per_pixel
            misses += per_pixel > BORDER_RATIO
            if per_pixel > BORDER_RATIO:
                lines.append(f"border: {key}: {m} {per_pixel:.2f}x BORDER_CONSTANT's cost per filtered pixel")
    return lines, misses


def write_markdown(path, results, argv, cpu):
    labels = list(next(iter(results.values()))["methods"])
    out = ["# The augmentation set: quality and cost", "",
           f"Generated by `python3 bench/augmentation/run.py {' '.join(argv)}` on {cpu}, kernels "
           f"{os.environ.get('MIPWARP_KERNELS', 'best')}, cv2 {cv2.__version__} (pip), mipwarp {mipwarp.__version__}, "
           "one thread, one-shot 256 x 256 RGB uint8 warps. Each cell: box PSNR (dB, 8-bit peak) / time as a "
           "multiple of cv2 INTER_LINEAR's on the same case (medians of interleaved rounds).", "",
           "| case | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    for key, r in results.items():
        cells = [f"{r['methods'][m]['psnr']:.1f} / {r['methods'][m]['ratio']:.2f}x" for m in labels]
        out.append(f"| {key} | " + " | ".join(cells) + " |")
    lines, misses = verdicts(results)
    out += ["", f"Issue 30's checks: {misses} missed.", ""] + [f"- {line}" for line in lines]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def plot(path, results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = list(next(iter(results.values()))["methods"])
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for m in labels:
        ratios = [r["methods"][m]["ratio"] for r in results.values()]
        dbs = [r["methods"][m]["psnr"] for r in results.values()]
        ax.scatter(ratios, dbs, s=10, alpha=0.35)
        ax.scatter([np.exp(np.mean(np.log(ratios)))], [np.mean(dbs)], s=70, marker="D", label=m,
                   color=ax.collections[-1].get_facecolor()[0][:3])
    ax.set_xscale("log")
    ax.set_xlabel("time / cv2 INTER_LINEAR's (one-shot, one thread)")
    ax.set_ylabel("box PSNR (dB)")
    ax.set_title("augmentation set: each case (dots), geometric-mean time and mean PSNR (diamonds)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--inner", type=int, default=3, help="warps per timed call")
    ap.add_argument("--samples", type=int, default=16, help="the box reference's samples per pixel side")
    ap.add_argument("--borders", default=",".join(BORDERS))
    ap.add_argument("--warps", default=None, help="comma-separated names of bench/augmentation/cases.py's warps")
    ap.add_argument("--quick", action="store_true", help="4 rounds, 8 x 8 samples")
    ap.add_argument("--out", default=None, help="markdown table")
    ap.add_argument("--plot", default=None, help="PNG of quality against time")
    ap.add_argument("--json", default=None)
    ap.add_argument("--json-lines", action="store_true", help="one JSON object per case on stdout (run_perf.py)")
    args = ap.parse_args()
    if args.quick:
        args.repeats, args.samples = 4, 8
    cv2.setNumThreads(1)
    mipwarp.setNumThreads(1)
    names = args.warps.split(",") if args.warps else None
    unknown = set(names or []) - set(warps())
    if unknown:
        ap.error(f"no such warp: {', '.join(sorted(unknown))}; the warps: {', '.join(warps())}")
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    print(f"CPU: {cpu}; cv2 {cv2.__version__}; mipwarp {mipwarp.__version__}; "
          f"MIPWARP_KERNELS={os.environ.get('MIPWARP_KERNELS', '')}")
    cases = make_cases(tuple(args.borders.split(",")), names)
    results = evaluate(cases, method_list(), args.repeats, args.samples, args.inner)
    lines, misses = verdicts(results)
    print(f"\nissue 30's checks: {misses} missed")
    for line in lines:
        print("  " + line)
    if args.out:
        write_markdown(args.out, results, sys.argv[1:], cpu)
    if args.plot:
        plot(args.plot, results)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(cpu=cpu, cv2=cv2.__version__, results=results), f, indent=1)
    if args.json_lines:
        for key, r in results.items():
            print(json.dumps(dict(kind="augmentation", key=key, cv2=cv2.__version__, **r)))


if __name__ == "__main__":
    main()
