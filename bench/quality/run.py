"""Quality of mipwarp against supersampled references, OpenCV, ImageMagick and OpenImageIO.

    python bench/quality/run.py --out docs/quality

writes table.md (PSNR and SNR per scene and method, time per call, for the box
and the smooth reference, and the frontier: which mipwarp filter matches each
costly cv2 recipe), montage.png (one crop of every method, as the paper's
Figure 5) and psnr_vs_time.png. cv2 and mipwarp run on one thread, timed in
this process by the median CPU time of --repeats rounds that call every
method in turn.
References and the outputs of the external tools (ImageMagick takes minutes on
the plane scenes; run under MAGICK_THREAD_LIMIT=1 for one thread there too)
are cached under --cache, keyed by the scene's content. --scenes and --methods
restrict a run (for iterating; the files written then hold only those).

    python bench/quality/run.py --check-reference

measures the smooth reference's quadrature error instead: each scene's top,
middle and bottom rows at the default spacing against half of it.
"""
import argparse
import dataclasses
import functools
import hashlib
import json
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import methods  # noqa: E402
import reference  # noqa: E402
import scenes  # noqa: E402
from methods import mipwarp  # noqa: E402

# The paper's filter: Eq. 1, texel centres inside the quad, a Gaussian falloff
# (the paper gives no a; 2 puts e^-2 on the quad's edge, like EWA's exp(-2 r^2)).
PAPER = dict(filter=mipwarp.FILTER_GAUSSIAN, lod=mipwarp.LOD_PAPER, alpha=2.0)
# The grid the defaults are chosen from: FILTER_GAUSSIAN under each lod.
SWEEP = [dict(lod=lod, alpha=alpha, texels=texels)
         for lod in (mipwarp.LOD_PAPER, mipwarp.LOD_AREA)
         for alpha in (0.0, 0.5, 1.0, 2.0, 4.0) for texels in (16, 32, 64)]

# (label, function, external): the external tools are slow and do not change, so
# their outputs are cached; everything in-process is rerun and timed together.
METHODS = [
    ("cv2 INTER_NEAREST", methods.opencv(cv2.INTER_NEAREST), False),
    ("cv2 INTER_LINEAR", methods.opencv(cv2.INTER_LINEAR), False),
    ("cv2 INTER_CUBIC", methods.opencv(cv2.INTER_CUBIC), False),
    ("cv2 INTER_LANCZOS4", methods.opencv(cv2.INTER_LANCZOS4), False),
    ("cv2 supersample k=2", methods.supersample(2), False),
    ("cv2 supersample k=4", methods.supersample(4), False),
    ("cv2 supersample k=8", methods.supersample(8), False),
    ("cv2 pyrDown + INTER_LINEAR", methods.pyramid_linear, False),
    ("mipwarp TRILINEAR", methods.ours(filter=mipwarp.FILTER_TRILINEAR), False),
    ("mipwarp GAUSSIAN paper M=16", methods.ours(texels=16, **PAPER), False),
    ("mipwarp GAUSSIAN paper M=32", methods.ours(texels=32, **PAPER), False),
    ("mipwarp GAUSSIAN paper M=64", methods.ours(texels=64, **PAPER), False),
    ("mipwarp GAUSSIAN M=8", methods.ours(texels=8), False),
    ("mipwarp GAUSSIAN M=16", methods.ours(texels=16), False),
    ("mipwarp GAUSSIAN M=32 (default)", methods.ours(), False),
    ("mipwarp GAUSSIAN M=64", methods.ours(texels=64), False),
    ("mipwarp EWA (smooth mode)", methods.ours(filter=mipwarp.FILTER_EWA), False),
    ("ImageMagick EWA", methods.imagemagick, True),
    ("OIIO aniso", methods.oiio, True),
]
DEFAULT = "mipwarp GAUSSIAN M=32 (default)"
SMOOTH = "mipwarp EWA (smooth mode)"
# Each reference's own mode: the default for the box, FILTER_EWA for the smooth pixel.
OURS = {"box": DEFAULT, "smooth": SMOOTH}
PEERS = ("ImageMagick EWA", "OIIO aniso")
# (label, reference the PSNR under it is against)
MONTAGE = [("reference (box)", "box"), ("cv2 INTER_LINEAR", "box"), ("mipwarp TRILINEAR", "box"),
           ("mipwarp GAUSSIAN paper M=32", "box"), (DEFAULT, "box"), ("reference (smooth)", "smooth"),
           (SMOOTH, "smooth"), ("ImageMagick EWA", "smooth"), ("OIIO aniso", "smooth")]
MONTAGE_SCENE = "text_plane"
# The knobs, drawn as lines on the plot: mipwarp's texel budget and cv2's supersampling factor.
KNOBS = [["mipwarp GAUSSIAN M=8", "mipwarp GAUSSIAN M=16", DEFAULT, "mipwarp GAUSSIAN M=64"],
         ["mipwarp GAUSSIAN paper M=16", "mipwarp GAUSSIAN paper M=32", "mipwarp GAUSSIAN paper M=64"],
         ["cv2 INTER_LINEAR", "cv2 supersample k=2", "cv2 supersample k=4", "cv2 supersample k=8"]]
# The frontier: a cv2 recipe costing more than this many times INTER_LINEAR should be
# matched in quality by a mipwarp filter that is no slower (issue 25).
COSTLY = 1.5
# PSNR within this of a recipe's matches it: where both compute the same mean (the 4x shrink
# supersampled 8x and the default's tent cover), float rounding leaves them 1e-6 dB apart.
MATCH_DB = 0.01


def scene_key(scene):
    h = hashlib.sha1(scene.texture.tobytes())
    h.update(np.ascontiguousarray(scene.M, np.float64).tobytes())
    h.update(repr((scene.dsize, scene.border)).encode())
    return h.hexdigest()[:16]


def cached(cache, name, compute):
    """compute() -> (image, seconds), stored as name.npy and name.json."""
    path = os.path.join(cache, name)
    if os.path.exists(path + ".npy"):
        with open(path + ".json") as f:
            return np.load(path + ".npy"), json.load(f)["seconds"]
    image, seconds = compute()
    np.save(path + ".npy", image)
    with open(path + ".json", "w") as f:
        json.dump({"seconds": seconds}, f)
    return image, seconds


def psnr(ref, img):
    return 10 * np.log10(1.0 / np.mean((ref.astype(np.float64) - img) ** 2))


def snr(ref, img):
    """The paper's SNR: the reference's power over the error's."""
    ref = ref.astype(np.float64)
    return 10 * np.log10(np.sum(ref ** 2) / np.sum((ref - img) ** 2))


def slug(label):
    return "".join(c if c.isalnum() else "_" for c in label)


def evaluate(scene_list, method_list, cache, samples, repeats):
    """results[scene][method] = dict(image, seconds, psnr/snr per reference)."""
    results = {}
    for scene in scene_list:
        key = scene_key(scene)
        refs = {"box": cached(cache, f"ref_box_S{samples}_{key}",
                              lambda: (reference.render(scene, "box", samples), 0.0))[0],
                "smooth": cached(cache, f"ref_smooth_q{reference.SPACING:g}_{key}",
                                 lambda: (reference.render(scene, "smooth"), 0.0))[0]}
        row = {f"reference ({kind})": {"image": ref, "seconds": float("nan")} for kind, ref in refs.items()}
        in_process = {label: functools.partial(run, scene) for label, run, external in method_list if not external}
        # The first call of each is its image and its warm-up.
        images = {label: call() for label, call in in_process.items()}
        times = methods.median_times(in_process, repeats)
        for label, run, external in method_list:
            if external:
                image, seconds = cached(cache, f"{slug(label)}_{key}", lambda: run(scene, cache))
            else:
                image, seconds = images[label], times[label]
            entry = {"image": image, "seconds": seconds}
            for kind, ref in refs.items():
                entry[f"psnr_{kind}"] = psnr(ref, image)
                entry[f"snr_{kind}"] = snr(ref, image)
            row[label] = entry
            print(f"{scene.name:14s} {label:34s} box {entry['psnr_box']:6.2f} smooth {entry['psnr_smooth']:6.2f} "
                  f"dB  {seconds * 1e3:9.1f} ms", flush=True)
        results[scene.name] = row
    return results


def table(scene_list, method_list, results, metric):
    names = [s.name for s in scene_list]
    lines = ["| method | " + " | ".join(names) + " | ms per call (mean) |",
             "|---" * (len(names) + 2) + "|"]
    for label, _, _ in method_list:
        cells = []
        for n in names:
            value = results[n][label][metric]
            best = max(results[n][m][metric] for m, _, _ in method_list)
            cells.append(f"**{value:.2f}**" if value == best else f"{value:.2f}")
        ms = np.mean([results[n][label]["seconds"] for n in names]) * 1e3
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {ms:.1f} |")
    return "\n".join(lines)


def frontier(scene_list, method_list, results, metric):
    """On each minification scene, each cv2 method costing more than COSTLY x INTER_LINEAR
    and the mipwarp method of the highest PSNR among those at least as good (to MATCH_DB)
    and no slower."""
    labels = [label for label, _, _ in method_list]
    ours = [label for label in labels if label.startswith("mipwarp ")]
    lines = [f"| scene | cv2 recipe | dB | ms | x INTER_LINEAR | best mipwarp at least as good and no slower "
             "| its dB | its ms |", "|---" * 8 + "|"]
    for s in scene_list:
        if not s.minifies:
            continue
        r = results[s.name]
        linear = r["cv2 INTER_LINEAR"]["seconds"]
        for label in labels:
            recipe = r[label]
            if not label.startswith("cv2 ") or recipe["seconds"] <= COSTLY * linear:
                continue
            matches = [m for m in ours if r[m][metric] >= recipe[metric] - MATCH_DB
                       and r[m]["seconds"] <= recipe["seconds"]]
            best = max(matches, key=lambda m: r[m][metric], default=None)
            found = (f"{best.replace('mipwarp ', '')} | {r[best][metric]:.2f} | {r[best]['seconds'] * 1e3:.2f}"
                     if best else "none | - | -")
            lines.append(f"| {s.title} | {label.replace('cv2 ', '')} | {recipe[metric]:.2f} | "
                         f"{recipe['seconds'] * 1e3:.2f} | {recipe['seconds'] / linear:.1f} | {found} |")
    return "\n".join(lines)


def summary(scene_list, results):
    """Each reference's own mode against the best peer, both references side by side
    (the README's table): the default under the box, FILTER_EWA under the smooth one;
    under magnification the peer is cv2's INTER_LINEAR."""
    head = ["scene"]
    for kind in ("box", "smooth"):
        head += [f"{kind}: {OURS[kind].replace('mipwarp ', '')}", f"{kind}: best peer", "margin"]
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    for s in scene_list:
        r = results[s.name]
        cells = [s.title]
        for kind in ("box", "smooth"):
            metric = f"psnr_{kind}"
            peer = max(PEERS, key=lambda p: r[p][metric]) if s.minifies else "cv2 INTER_LINEAR"
            peer_name = {"ImageMagick EWA": "IM", "OIIO aniso": "OIIO"}.get(peer, peer)
            ours = r[OURS[kind]][metric]
            cells += [f"{ours:.2f}", f"{r[peer][metric]:.2f} ({peer_name})", f"{ours - r[peer][metric]:+.2f}"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def sweep(scene_list, results, repeats):
    """Mean PSNR over the scenes of each FILTER_GAUSSIAN setting of the grid, both references."""
    refs = {s.name: (results[s.name]["reference (box)"]["image"], results[s.name]["reference (smooth)"]["image"])
            for s in scene_list}
    planes = [i for i, s in enumerate(scene_list) if s.name.endswith("_plane")]
    runs = [methods.ours(**params) for params in SWEEP]
    images, times = [], []
    for s in scene_list:
        images.append([run(s) for run in runs])
        times.append(methods.median_times({i: functools.partial(run, s) for i, run in enumerate(runs)}, repeats))
    lines = ["| lod | alpha | texels | mean PSNR, box | box, plane scenes | mean PSNR, smooth | smooth, plane scenes "
             "| ms per call (mean) |", "|---|---|---|---|---|---|---|---|"]
    for i, params in enumerate(SWEEP):
        box, smooth, ms = [], [], []
        for j, s in enumerate(scene_list):
            box.append(psnr(refs[s.name][0], images[j][i]))
            smooth.append(psnr(refs[s.name][1], images[j][i]))
            ms.append(times[j][i] * 1e3)
        lod = "LOD_PAPER" if params["lod"] == mipwarp.LOD_PAPER else "LOD_AREA"
        on_planes = [f"{np.mean([v[i] for i in planes]):.2f}" if planes else "-" for v in (box, smooth)]
        lines.append(f"| {lod} | {params['alpha']:g} | {params['texels']} | {np.mean(box):.2f} | {on_planes[0]} | "
                     f"{np.mean(smooth):.2f} | {on_planes[1]} | {np.mean(ms):.1f} |")
        print(lines[-1], flush=True)
    return "\n".join(lines)


def write_table(path, scene_list, method_list, results, samples, repeats, sweep_table):
    parts = ["# Quality table", "",
             "Generated by `python bench/quality/run.py`. References of the bilinear level-0 texture: the box by "
             f"{samples}x{samples} jittered stratified samples per pixel, the smooth one by quadrature, samples at "
             f"most {reference.SPACING:g} texel apart. PSNR with peak 1 (images in [0, 1]); SNR is "
             "10 log10(sum ref^2 / sum err^2). Times: cv2 and mipwarp on one thread, the median CPU time of "
             f"{repeats} rounds that call every method in turn in one process, mipwarp's pyramid build included; "
             "ImageMagick's (one call's wall time, as cached) includes its PNG I/O and OIIO's is one Python call per pixel.", ""]
    has = {label for label, _, _ in method_list}
    if {DEFAULT, SMOOTH, "cv2 INTER_LINEAR", *PEERS} <= has:
        parts += ["## Each reference's mode against the best peer, PSNR (dB)", "", summary(scene_list, results), ""]
    for kind, what in (("box", "box reference (the pixel's unit square)"),
                       ("smooth", "smooth reference (Gaussian exp(-2 r^2) over the disc of radius 1 px)")):
        parts += [f"## PSNR (dB), {what}", "", table(scene_list, method_list, results, f"psnr_{kind}"), ""]
    planes = [s for s in scene_list if s.name.endswith("_plane")]
    if planes:
        parts += ["## SNR (dB) on the plane scenes, box reference (the paper's Table 1 measure)", "",
                  table(planes, method_list, results, "snr_box"), ""]
    if "cv2 INTER_LINEAR" in has and any(s.minifies for s in scene_list):
        for kind in ("box", "smooth"):
            parts += [f"## The frontier, {kind} reference: each cv2 recipe costing more than {COSTLY:g}x "
                      f"INTER_LINEAR against mipwarp (as good: within {MATCH_DB:g} dB)", "", frontier(scene_list, method_list, results, f"psnr_{kind}"),
                      ""]
    if sweep_table:
        parts += ["## FILTER_GAUSSIAN settings: mean PSNR over the scenes (the defaults are chosen here)", "",
                  sweep_table, ""]
    with open(path, "w") as f:
        f.write("\n".join(parts))


def montage(path, scene, results, shown_list=MONTAGE):
    """A crop of each (label, reference) of `shown_list` in `scene`, with its PSNR under that reference."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x, y, w, h = scene.crop
    cols = 3
    rows = (len(shown_list) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(cols * 3.2, rows * 2.6), squeeze=False)
    for ax, shown in zip(axes.flat, shown_list + [None] * (rows * cols - len(shown_list))):
        ax.axis("off")
        if shown is None or shown[0] not in results[scene.name]:
            continue
        label, kind = shown
        entry = results[scene.name][label]
        crop = np.clip(entry["image"][y:y + h, x:x + w], 0, 1)
        ax.imshow(cv2.resize(crop, (w * 2, h * 2), interpolation=cv2.INTER_NEAREST), cmap="gray", vmin=0, vmax=1)
        sub = "" if label.startswith("reference") else f"\n{entry[f'psnr_{kind}']:.2f} dB against the {kind} reference"
        ax.set_title(label + sub, fontsize=8)
    fig.suptitle(f"{scene.title}: destination crop x={x}..{x + w}, y={y}..{y + h} (2x nearest zoom)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    # The montage is grey: store it as such, at a third of the size.
    cv2.imwrite(path, cv2.cvtColor(cv2.imread(path), cv2.COLOR_BGR2GRAY), [cv2.IMWRITE_PNG_COMPRESSION, 9])


def colour(label):
    return {"mipwarp": "tab:red", "cv2": "tab:blue"}.get(label.split()[0], "tab:grey")


def plot(path, scene_list, method_list, results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    mini = [s.name for s in scene_list if s.minifies]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, kind in zip(axes, ("box", "smooth")):
        point = {}
        for label, _, _ in method_list:
            t = np.mean([results[n][label]["seconds"] for n in mini]) * 1e3
            p = np.mean([results[n][label][f"psnr_{kind}"] for n in mini])
            point[label] = (t, p)
            ax.scatter(t, p, s=18, color=colour(label))
            ax.annotate(label.replace("mipwarp ", "").replace("GAUSSIAN ", ""), (t, p), fontsize=6, xytext=(3, 2),
                        textcoords="offset points")
        for knob in KNOBS:
            shown = [point[label] for label in knob if label in point]
            ax.plot(*zip(*shown), color=colour(knob[-1]), alpha=0.4, lw=1)
        ax.set_xscale("log")
        ax.set_xlabel("ms per call, one thread (mean over minification scenes of the medians)")
        ax.set_ylabel(f"mean PSNR (dB), {kind} reference")
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def check_reference(scene_list):
    """The smooth reference's quadrature at reference.SPACING against half of it,
    on four rows at the top, middle and bottom of each scene (the top rows of the
    planes hold the longest footprints)."""
    for s in scene_list:
        w, h = s.dsize
        diffs = []
        for y0 in (0, h // 2, h - 4):
            strip = dataclasses.replace(s, M=np.array([[1, 0, 0], [0, 1, -y0], [0, 0, 1.0]]) @ s.M, dsize=(w, 4))
            coarse = reference.render(strip, "smooth").astype(np.float64)
            diffs.append(coarse - reference.render(strip, "smooth", spacing=reference.SPACING / 2))
        d = np.concatenate(diffs)
        print(f"{s.name:14s} spacing {reference.SPACING:g} against {reference.SPACING / 2:g}: "
              f"PSNR {psnr(np.zeros_like(d), d):.2f} dB, max |difference| {np.abs(d).max():.2e}", flush=True)


def add_common_arguments(parser):
    """--cache, --samples, --scenes and --repeats, as this harness and linear_light.py take them."""
    parser.add_argument("--cache", default=".cache/quality", help="references and external tools' outputs")
    parser.add_argument("--samples", type=int, default=32, help="S: S x S samples per reference pixel (>= 32)")
    parser.add_argument("--scenes", nargs="*", help="only these scenes (default: all)")
    parser.add_argument("--repeats", type=int, default=11, help="rounds of calls whose median times each method")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="docs/quality", help="directory for table.md, montage.png, psnr_vs_time.png")
    add_common_arguments(parser)
    parser.add_argument("--methods", nargs="*", help="only the methods whose label contains one of these "
                        "(default: all, and the FILTER_GAUSSIAN sweep)")
    parser.add_argument("--check-reference", action="store_true", help="measure the smooth reference's "
                        "quadrature error and exit")
    args = parser.parse_args()
    scene_list = [s for s in scenes.make_scenes() if not args.scenes or s.name in args.scenes]
    if args.check_reference:
        return check_reference(scene_list)
    os.makedirs(args.out, exist_ok=True)
    os.makedirs(args.cache, exist_ok=True)
    cv2.setNumThreads(1)
    mipwarp.setNumThreads(1)
    method_list = [m for m in METHODS if not args.methods or any(part in m[0] for part in args.methods)]
    results = evaluate(scene_list, method_list, args.cache, args.samples, args.repeats)
    if "cv2 INTER_LINEAR" in {label for label, _, _ in method_list}:
        print(frontier(scene_list, method_list, results, "psnr_box"), flush=True)
    sweep_table = None if args.methods else sweep(scene_list, results, args.repeats)
    write_table(os.path.join(args.out, "table.md"), scene_list, method_list, results, args.samples, args.repeats,
                sweep_table)
    shown = next((s for s in scene_list if s.name == MONTAGE_SCENE), scene_list[0])
    montage(os.path.join(args.out, "montage.png"), shown, results)
    plot(os.path.join(args.out, "psnr_vs_time.png"), scene_list, method_list, results)


if __name__ == "__main__":
    main()
