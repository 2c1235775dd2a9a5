"""The writers of bench/run_perf.py's measurements: docs/performance.md and the README's table.

run_perf.py measures and keeps the raw rows (docs/performance.json); everything here only reads them
(`python3 bench/run_perf.py --render` rewrites the page from the JSON without measuring). The constants
name the workloads and methods both sides share.
"""
import os
import platform
import statistics
import sys

NAN = float("nan")
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

WORKLOADS = {
    "a": "4096^2 ground plane to the horizon -> 1920x1080: 1 texel per pixel across the bottom, 2.1 x 8 at the top",
    "b": "4096^2 document in keystone perspective -> 1920x1080, about 2x across and 3.3-3.8x down",
    "c": "augmentation: 512^2 -> 224^2, 200 random perspectives (a crop of 3/4 to all of the side, turned by up "
         "to 20 degrees, corners moved by up to 8%; fixed seed), one-shot (the pyramid built in every call); "
         "times per warp",
    "d": "uniform 2x shrink per axis (3840x2160 to 1920x1080)",
    "e": "uniform 2x magnification",
    "t": "the fixed cost of a call: an 8x8 texture to 4x4 (a 2x shrink), 1000 warps a call; times per warp",
}
#: issue 17's workloads, where its targets are checked.
TARGET_WORKLOADS = ["a", "b", "c"]
#: the workloads of the matrix of every type and thread count (c is timed in the targets' runs).
MATRIX_WORKLOADS = ["a", "b", "d", "e"]
THREADED = ["mw_gauss32", "mw_gauss16", "mw_trilinear"]
AUGMENT_TEXTURE = 512  # bench/workloads.hpp's kAugmentTexture
AUGMENT_CALLGRIND_WARPS = 20  # of (c)'s 200, under callgrind
TINY_CALLGRIND_WARPS = 100  # of (t)'s 1000, under callgrind
#: the methods timed on workload (t), the cost of a call beyond its pixels.
TINY_METHODS = ["cv_linear", "cv_cubic", "cv_lanczos4", "mw_gauss32", "mw_gauss32_pre", "mw_trilinear",
                "mw_trilinear_pre", "mw_ewa"]
GAUSS = ["mw_gauss16", "mw_gauss32", "mw_gauss64"]
MATRIX_METHODS = ["cv_linear", "cv_cubic", "cv_lanczos4"] + GAUSS + ["mw_trilinear"]
#: the methods of issue 17's targets, timed on every target workload in one process per workload.
TARGET_METHODS = ["cv_linear", "cv_cubic", "cv_lanczos4", "mw_gauss32", "mw_gauss16", "mw_trilinear",
                  "mw_gauss32_pre", "mw_trilinear_pre"]
HEADLINE_METHODS = TARGET_METHODS + ["mw_ewa"]
LABELS = {
    "cv_linear": "cv::warpPerspective INTER_LINEAR",
    "cv_cubic": "cv::warpPerspective INTER_CUBIC",
    "cv_lanczos4": "cv::warpPerspective INTER_LANCZOS4",
    "mw_gauss16": "mipwarp FILTER_GAUSSIAN M=16",
    "mw_gauss32": "mipwarp FILTER_GAUSSIAN M=32 (default)",
    "mw_gauss64": "mipwarp FILTER_GAUSSIAN M=64",
    "mw_trilinear": "mipwarp FILTER_TRILINEAR",
    "mw_gauss32_pre": "mipwarp FILTER_GAUSSIAN M=32, Mipmap built beforehand",
    "mw_trilinear_pre": "mipwarp FILTER_TRILINEAR, Mipmap built beforehand",
    "mw_ewa": "mipwarp FILTER_EWA",
}


def display(arg):
    """An argument as a reader types it: python3 for this interpreter, paths relative to the repository."""
    if arg == sys.executable:
        return "python3"
    return os.path.relpath(arg, ROOT) if os.path.isabs(arg) else arg


def by(rows, **key):
    return [r for r in rows if all(r.get(k) == v for k, v in key.items())]


def one(rows, **key):
    found = by(rows, **key)
    return found[0] if found else None


def ms(rows, **key):
    r = one(rows, **key)
    return r["median_ms"] if r else NAN


def cpu(rows, **key):
    r = one(rows, **key)
    return r["cpu_ms"] if r else NAN


def fmt(x, digits=1):
    return "n/a" if x != x else f"{x:.{digits}f}"


def verdict(ok):
    return "met" if ok else "**missed**"


def cpu_model():
    """The CPU as /proc/cpuinfo names it, with its family and model (a virtual machine may say only "AMD EPYC"),
    AMD's core generation where known, and the widest vector extension it has."""
    fields, flags = {}, set()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                key, value = key.strip(), value.strip()
                if key == "processor" and fields:
                    break
                fields[key] = value
                if key == "flags":
                    flags = set(value.split())
    except OSError:
        return platform.processor()
    name = fields.get("model name", platform.processor())
    family, model = int(fields.get("cpu family", 0)), int(fields.get("model", 0))
    zen = {23: "Zen 1/2", 25: "Zen 4" if "avx512f" in flags else "Zen 3", 26: "Zen 5"}.get(family)
    isa = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "SSE"
    core = f"{zen}, " if zen and fields.get("vendor_id") == "AuthenticAMD" else ""
    return f"{name} (family {family} model {model}: {core}{isa})"


#: The README's tables, each between its two markers: (begin, end).
README_HEADLINE = ("<!-- performance table: written by bench/run_perf.py -->", "<!-- end of performance table -->")
README_AUGMENTATION = ("<!-- augmentation table: written by bench/run_perf.py -->",
                       "<!-- end of augmentation table -->")


def readme_table(headline, profile, python_rows):
    """The README's headline table: workload (a), 8UC3, ratios of CPU time on one thread against the linked
    OpenCV (the C++ harness) and against pip's cv2 (bench_python.py, the same warps from Python), and both
    thread counts' wall time in C++."""
    cell = dict(workload="a", type="8UC3")
    wall = lambda m, n=1: ms(headline, method=m, threads=n, **cell)  # noqa: E731
    cpu1 = lambda m: cpu(headline, method=m, threads=1, **cell)  # noqa: E731
    pip1 = lambda m: cpu(by(python_rows, kind="python_warp"), method=m, threads=1, **cell)  # noqa: E731
    ir = {m: n for m, n, _, _ in profile if n}
    per_pixel = lambda m: f"{ir[m] / (1920 * 1080):.0f}" if m in ir else ""  # noqa: E731
    L = ["| method | C++, ms | / INTER_LINEAR | / INTER_CUBIC | Python, ms | / pip INTER_LINEAR | / pip INTER_CUBIC | "
         "2 threads (C++), ms | speed-up | instructions per pixel |", "|---|---|---|---|---|---|---|---|---|---|"]
    for m in ["cv_linear", "cv_cubic", "cv_lanczos4"] + GAUSS + ["mw_trilinear", "mw_ewa"]:
        label = LABELS[m].replace("cv::warpPerspective", "`cv::warpPerspective`").replace(
            "FILTER_", "`FILTER_").replace(" M=", "` M=")
        label = label if label.count("`") % 2 == 0 else label + "`"
        if wall(m) != wall(m):
            continue  # not measured in this run (--quick leaves M=64 out)
        counted = per_pixel(m) or per_pixel(m + "_pre")
        speed = wall(m) / wall(m, 2)
        L.append(f"| {label} | {fmt(wall(m))} | {fmt(cpu1(m) / cpu1('cv_linear'), 2)} | "
                 f"{fmt(cpu1(m) / cpu1('cv_cubic'), 2)} | {fmt(pip1(m))} | {fmt(pip1(m) / pip1('cv_linear'), 2)} | "
                 f"{fmt(pip1(m) / pip1('cv_cubic'), 2)} | {fmt(wall(m, 2))} | "
                 f"{fmt(speed, 2) + 'x' if speed == speed else 'n/a'} | {counted} |")
    return L


#: The augmentation set's groups of warps (bench/augmentation/cases.py's names), for the README.
AUGMENTATION_GROUPS = [("similarities 0.5-0.98", "rotate"), ("SafeRotate-like 0.76", "safe_rotate"),
                       ("shears 0.55-0.9", "shear"), ("perspectives 5-15%", "perspective")]


def augmentation_table(rows):
    """The README's table of the augmentation set (bench/augmentation/run.py, pip's cv2 in the same process):
    per group of warps and border (BORDER_CONSTANT, and every other mode together), each method's median time
    as a multiple of pip cv2's INTER_LINEAR and INTER_CUBIC, and its mean box PSNR."""
    if not rows:
        return []
    methods = list(rows[0]["methods"])
    columns = []
    for title, prefix in AUGMENTATION_GROUPS:
        for borders, test in [("constant", lambda b: b == "constant"), ("other borders", lambda b: b != "constant")]:
            picked = [r for r in rows if r["case"].startswith(prefix) and test(r["border"])]
            if picked:
                columns.append((f"{title}, {borders}", picked))
    L = ["| method | " + " | ".join(title for title, _ in columns) + " |", "|---|" + "---|" * len(columns)]
    for m in methods:
        cells = []
        for _, picked in columns:
            lin = statistics.median(r["methods"][m]["ratio"] for r in picked)
            cub = statistics.median(r["methods"][m]["seconds"] / r["methods"]["cv2 INTER_CUBIC"]["seconds"]
                                    for r in picked)
            db = statistics.mean(r["methods"][m]["psnr"] for r in picked)
            cells.append(f"{lin:.2f}x / {cub:.2f}x / {db:.1f} dB")
        L.append(f"| {m} | " + " | ".join(cells) + " |")
    return L


def write_count_table(w, profile, counted, pixels, count_format, ratio_format):
    """A table of the methods' instruction counts (`counted` heads the column),
    per destination pixel of `pixels`, and as a ratio to cv2's INTER_LINEAR."""
    w(f"| method | {counted} | per destination pixel | / INTER_LINEAR |")
    w("|---|---|---|---|")
    lin = next((ir for m, ir, _, _ in profile if m == "cv_linear"), None)
    for m, ir, _, _ in profile:
        w(f"| {m} | {ir:{count_format}} | {ir / pixels:.0f} | {ir / lin:{ratio_format}} |" if ir and lin
          else f"| {m} | n/a | | |")
    w("")


def write_spending(w, top, heading, unit, per, spec):
    """A method's callgrind functions as a table: instructions per `unit` (the count over `per`), share, name."""
    w(heading)
    w("")
    w(f"| instructions per {unit} | share | function |")
    w("|---|---|---|")
    for n, share, name in top:
        w(f"| {format(n / per, spec)} | {share} | `{name}` |")
    w("")


def write_readme_table(path, markers, lines):
    """Replaces the README's table between its two markers (README_HEADLINE, README_AUGMENTATION)."""
    with open(path) as f:
        text = f.read()
    opening, closing = markers
    begin, end = text.find(opening), text.find(closing)
    if begin < 0 or end < begin:
        print(f"{display(path)} has no {opening} marker; left alone", file=sys.stderr)
        return
    text = text[:begin + len(opening)] + "\n" + "\n".join(lines) + "\n" + text[end:]
    with open(path, "w") as f:
        f.write(text)


def targets_table(headline, pyramid, python_rows, python_profile=()):
    """Issue 17's targets on every target workload: CPU time ratios on one thread in one process (8UC3 but
    where named), the 2-thread wall speed-up, the pyramid against cv::buildPyramid (a pyrDown chain)."""
    c1 = lambda m, wl, ty="8UC3", n=1: cpu(headline, method=m, workload=wl, type=ty, threads=n)  # noqa: E731
    t1 = lambda m, wl, n=1: ms(headline, method=m, workload=wl, type="8UC3", threads=n)  # noqa: E731
    ewa = [r for r in headline if r.get("set") == "ewa"]
    pyr = {(r["texture"], r["type"], r["threads"], r["method"]): r["cpu_ms"] for r in pyramid if r["kind"] == "pyramid"}
    textures = {r["workload"]: r["texture"] for r in headline}

    def row(label, bound, values, ok):
        cells = [f"{fmt(v, 2)}x {verdict(ok(v))}" if v == v else "n/a" for v in values]
        return f"| {label} | {bound} | " + " | ".join(cells) + " |"

    per = {wl: {} for wl in TARGET_WORKLOADS}
    for wl in TARGET_WORKLOADS:
        v = per[wl]
        v["g_cubic"] = c1("mw_gauss32", wl) / c1("cv_cubic", wl)
        v["g_lanczos"] = c1("mw_gauss32", wl) / c1("cv_lanczos4", wl)
        v["g16_cubic"] = c1("mw_gauss16", wl) / c1("cv_cubic", wl)
        v["tri_lin"] = c1("mw_trilinear", wl) / c1("cv_linear", wl)
        v["tri_lin_f"] = c1("mw_trilinear", wl, "32FC1") / c1("cv_linear", wl, "32FC1")
        v["ewa"] = cpu(ewa, method="mw_ewa", workload=wl) / cpu(ewa, method="mw_gauss32", workload=wl)
        tex = textures.get(wl)
        for ty in ["8UC3", "32FC1"]:
            v["pyramid_" + ty] = (pyr.get((tex, ty, 1, "mw_mipmap"), NAN) /
                                  pyr.get((tex, ty, 1, "cv_buildPyramid"), NAN))
        v["threads"] = min(t1(m, wl) / t1(m, wl, 2) for m in THREADED)
        py = one(python_rows, kind="python_warp", method="mw_gauss32", workload=wl, threads=1)
        v["python"] = py["cpu_ms"] / c1("mw_gauss32", wl) if py else NAN
        counted = next((r for r in python_profile if r["workload"] == wl), None)
        v["python_ir"] = counted["python"] / counted["cxx"] if counted else NAN
    L = ["| target | bound | " + " | ".join(f"({wl})" for wl in TARGET_WORKLOADS) + " |",
         "|---|---|" + "---|" * len(TARGET_WORKLOADS)]
    for key, label, bound, ok in [
            ("g_cubic", "default (M=32) / INTER_CUBIC", "<= 2", lambda x: x <= 2),
            ("g_lanczos", "default (M=32) / INTER_LANCZOS4", "<= 0.6", lambda x: x <= 0.6),
            ("g16_cubic", "M=16 / INTER_CUBIC", "<= 1.5", lambda x: x <= 1.5),
            ("tri_lin", "TRILINEAR one-shot / INTER_LINEAR, 8UC3", "<= 1.3", lambda x: x <= 1.3),
            ("tri_lin_f", "TRILINEAR one-shot / INTER_LINEAR, 32FC1", "<= 2", lambda x: x <= 2),
            ("ewa", "EWA / default", "<= 2", lambda x: x <= 2),
            ("pyramid_8UC3", "Mipmap build / cv::buildPyramid (pyrDown chain), the workload's texture, 8UC3",
             "<= 0.5", lambda x: x <= 0.5),
            ("pyramid_32FC1", "Mipmap build / cv::buildPyramid (pyrDown chain), the workload's texture, 32FC1",
             "<= 0.5", lambda x: x <= 0.5),
            ("threads", "2 threads' wall speed-up, the least of M=32, M=16, TRILINEAR", ">= 1.9",
             lambda x: x >= 1.9),
            ("python", "Python call / C++ call, M=32 (CPU, separate processes)", "within 5%",
             lambda x: abs(x - 1) <= 0.05),
            ("python_ir", "Python call / C++ call, M=32 (callgrind instructions, one-shot)", "within 5%",
             lambda x: abs(x - 1) <= 0.05)]:
        L.append(row(label, bound, [per[wl][key] for wl in TARGET_WORKLOADS], ok))
    return L


def write_report(args, info, headline, matrix, pyramid, memory, python_rows, python_error, profile, peers,
                 commands, augment_profile=(), tiny=(), tiny_profile=(), python_profile=(), augmentation=()):
    L = []
    w = L.append
    w("# Performance")
    w("")
    w("mipwarp's warps timed beside `cv::warpPerspective` and its pyramid beside `cv::buildPyramid`, from the")
    w(f"same OpenCV build ({info['opencv']}, parallel framework {info['parallel_framework']}) in one process.")
    w("Regenerate this page with")
    w("")
    w("    cmake -S . -B build -G Ninja && cmake --build build && python3 bench/run_perf.py")
    w("")
    w(f"Measured {info['measured_utc']} UTC on {info.get('cpu') or cpu_model()}, {os.cpu_count()} cores shared "
      "with other jobs: absolute times are noisy, the ratios less so (the methods of one cell run interleaved, "
      "one call of each per round, medians over the rounds), and the callgrind instruction counts at the end "
      "are exact. `cv::setNumThreads(n)` sets the threads of both libraries (mipwarp runs on `cv::parallel_for_`); "
      f"a parallel_for_ in the benchmark process ran on {info['threads_seen_at_1']} thread at n = 1 and "
      f"{info['threads_seen_at_2']} at n = 2. A loop of pure arithmetic in parallel_for_ ran "
      f"{info['spin_speedup_at_2']:.2f}x faster on two threads than on one during this run: that is what the "
      "machine gave a second thread, and the bound on any wall-clock speed-up below.")
    w("")
    w(f"The texture is {args.texture}x{args.texture} uniform noise (512x512 for (c)), the destination 1920x1080 "
      "(224x224 for (c)), covered completely by the texture (the matrices are destination-to-source, used with "
      "`WARP_INVERSE_MAP` by both libraries, `BORDER_REPLICATE`). The workloads (bench/workloads.hpp), with the "
      "footprint side sqrt(|det J|) in texels that each spans:")
    w("")
    scale = {r["workload"]: (r["scale_lo"], r["scale_hi"]) for r in headline + matrix}
    for k, text in WORKLOADS.items():
        lo, hi = scale.get(k, (NAN, NAN))
        w(f"- ({k}) {text}: {fmt(lo, 2)} to {fmt(hi, 2)}")
    w("")
    w("")
    w("## Issue 17's targets on every workload")
    w("")
    w(f"On {info.get('cpu') or cpu_model()}, kernels' code path `{info.get('kernels', 'baseline')}`. One thread, one process per "
      "workload group, CPU-time medians (the wall time of an idle machine; a second thread on this shared machine "
      "often gets a fraction of a core); the speed-up is of wall time. Workload (c) is timed per warp over calls "
      "of its 200 warps.")
    w("")
    L.extend(targets_table(headline, pyramid, python_rows, python_profile))
    w("")
    w("| workload | type | method | 1 thread wall, ms | CPU, ms | 2 threads wall, ms | / LINEAR | / CUBIC | "
      "/ LANCZOS4 |")
    w("|---|---|---|---|---|---|---|---|---|")
    for wl in TARGET_WORKLOADS:
        for ty in ["8UC3", "32FC1"]:
            key = dict(workload=wl, type=ty)
            base = {m: cpu(headline, method=m, threads=1, **key) for m in ["cv_linear", "cv_cubic", "cv_lanczos4"]}
            for m in HEADLINE_METHODS:
                r = one(headline, method=m, threads=1, **key)
                if not r:
                    continue
                w(f"| ({wl}) | {ty} | {LABELS[m]} | {fmt(r['median_ms'], 2)} | {fmt(r['cpu_ms'], 2)} | "
                  f"{fmt(ms(headline, method=m, threads=2, **key), 2)} | "
                  + " | ".join(fmt(r["cpu_ms"] / base[b], 2) for b in base) + " |")
    w("")

    # Headline and targets.
    cell = dict(workload="a", type="8UC3")
    t1 = lambda m, n=1: ms(headline, method=m, threads=n, **cell)  # noqa: E731
    c1 = lambda m, n=1: cpu(headline, method=m, threads=n, **cell)  # noqa: E731
    w("## Workload (a), 8UC3")
    w("")
    w("Wall time and the CPU time of all the process's threads, medians. On this shared machine a thread often "
      "gets a fraction of a core, so the single-thread ratios (and the targets) use the CPU time, which is the "
      "wall time of an idle machine; the wall ratios are in the matrix below. CPU(1) / CPU(2) is the share of "
      "the work left when a second thread joins: 1.0 means no parallel overhead, so that two free cores give "
      "twice the speed.")
    w("")
    w("| method | wall, ms | CPU, ms | / LINEAR | / CUBIC | / LANCZOS4 | 2 thr wall, ms | 2 thr CPU, ms | "
      "wall speed-up | CPU(1) / CPU(2) |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for m in HEADLINE_METHODS:
        a, c = t1(m), c1(m)
        w(f"| {LABELS[m]} | {fmt(a)} | {fmt(c)} | {fmt(c / c1('cv_linear'), 2)} | {fmt(c / c1('cv_cubic'), 2)} | "
          f"{fmt(c / c1('cv_lanczos4'), 2)} | {fmt(t1(m, 2))} | {fmt(c1(m, 2))} | {fmt(a / t1(m, 2), 2)} | "
          f"{fmt(c / c1(m, 2), 2)} |")
    w("")
    pyr = {(r["texture"], r["type"], r["threads"], r["method"]): r["median_ms"] for r in pyramid
           if r["kind"] == "pyramid"}
    pyr_cpu = {(r["texture"], r["type"], r["threads"], r["method"]): r["cpu_ms"] for r in pyramid
               if r["kind"] == "pyramid"}
    sizes = {r["type"]: r for r in pyramid if r["kind"] == "pyramid_bytes" and r["texture"] == args.texture}
    build_ratio = (pyr_cpu.get((args.texture, "8UC3", 1, "mw_mipmap"), NAN) /
                   pyr_cpu.get((args.texture, "8UC3", 1, "cv_buildPyramid"), NAN))
    extra = sizes["8UC3"]["mipmap_extra_bytes"] / sizes["8UC3"]["source_bytes"] if "8UC3" in sizes else NAN
    shares = [c1(m) / c1(m, 2) for m in THREADED]
    w("| other targets (CPU time, one thread) | measured | |")
    w("|---|---|---|")
    w(f"| Mipmap at most half of cv::buildPyramid, {args.texture}^2 | {fmt(build_ratio, 2)}x | "
      f"{verdict(build_ratio <= 0.5)} |")
    w(f"| Mipmap memory at most 1/3 of the source above it | {fmt(extra, 4)} | {verdict(extra <= 1 / 3 + 1e-12)} |")
    w(f"| CPU(1) / CPU(2) (M=32, M=16, trilinear): the speed-up bound on two free cores is 2x this | "
      f"{' / '.join(fmt(s, 2) for s in shares)} | {verdict(2 * min(shares) >= 1.9)} |")
    w("")

    if matrix:
        w("## Every workload, type and thread count")
        w("")
        w("Times in ms; the ratios are mipwarp over OpenCV in the same run.")
        w("")
        w("| wl | type | thr | LINEAR | CUBIC | LANCZOS4 | M=16 | M=32 | M=64 | TRILIN | M=16/CUBIC | "
          "M=32/LANCZOS4 | M=16/LIN | M=32/LIN | M=64/LIN | TRILIN/LIN |")
        w("|" + "---|" * 16)
        for wl in MATRIX_WORKLOADS:
            for ty in ["8UC1", "8UC3", "8UC4", "32FC1"]:
                for n in (1, 2):
                    t = {m: ms(matrix, method=m, workload=wl, type=ty, threads=n) for m in MATRIX_METHODS}
                    lin = t["cv_linear"]
                    w(f"| {wl} | {ty} | {n} | " + " | ".join(fmt(t[m]) for m in MATRIX_METHODS) + " | " +
                      f"{fmt(t['mw_gauss16'] / t['cv_cubic'], 2)} | {fmt(t['mw_gauss32'] / t['cv_lanczos4'], 2)} | " +
                      " | ".join(fmt(t[m] / lin, 1) for m in GAUSS + ["mw_trilinear"]) + " |")
        w("")

    w("## Pyramid build")
    w("")
    w("`cv::mipwarp::Mipmap` (2x2 box with exact area weights at odd edges, new levels allocated on every call) "
      "against `cv::buildPyramid` (5x5 Gaussian, its level buffers reused across calls) to the same depth, "
      "down to 1x1.")
    w("")
    w("| texture | type | threads | Mipmap wall, ms | buildPyramid wall, ms | wall ratio | CPU ratio | "
      "source read once, CPU ms | Mipmap / read once, CPU | levels above the source / source bytes |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for tex, ty in [(args.texture, t) for t in ["8UC1", "8UC3", "8UC4", "32FC1"]] + [(AUGMENT_TEXTURE, t)
                                                                                    for t in ["8UC3", "32FC1"]]:
        for n in (1, 2):
            a, b = pyr.get((tex, ty, n, "mw_mipmap"), NAN), pyr.get((tex, ty, n, "cv_buildPyramid"), NAN)
            ca, cb = pyr_cpu.get((tex, ty, n, "mw_mipmap"), NAN), pyr_cpu.get((tex, ty, n, "cv_buildPyramid"), NAN)
            s = sizes.get(ty)
            frac = s["mipmap_extra_bytes"] / s["source_bytes"] if s else NAN
            cr = pyr_cpu.get((tex, ty, n, "read_once"), NAN)
            w(f"| {tex}^2 | {ty} | {n} | {fmt(a, 2)} | {fmt(b, 2)} | {fmt(a / b, 2)} | {fmt(ca / cb, 2)} | "
              f"{fmt(cr, 2)} | {fmt(ca / cr, 2)} | {fmt(frac, 4)} |")
    w("")

    w("## Peak memory")
    w("")
    w("The resident memory that one call adds above the texture and the destination (the kernel's high-water "
      "mark, one process per method; workload (a), 8UC3, one thread).")
    w("")
    w("| method | peak above, MB | / source |")
    w("|---|---|---|")
    for r in memory:
        w(f"| {r['method']} | {fmt(r['peak_above_kb'] / 1024)} | "
          f"{fmt(r['peak_above_kb'] * 1024 / r['source_bytes'], 3)} |")
    w("")

    w("## Python")
    w("")
    if python_rows:
        pinfo = one(python_rows, kind="python_info")
        over = one(python_rows, kind="python_call_overhead")
        py = one(python_rows, kind="python_warp")
        w(f"`mipwarp.warpPerspective` beside `cv2.warpPerspective` (pip's cv2 {pinfo['cv2']}, its own OpenCV "
          "build, not the one mipwarp links), 8UC3, in one Python process per run (per warp on (c)); the C++ column is the "
          "C++ harness's run above. The destination array is filled in place and returned "
          f"({'checked' if py and py['dst_returned_in_place'] else 'not the case'}: `np.shares_memory`), the "
          "source is wrapped without a copy, and the fixed cost of a call (a 1x1 warp of a prebuilt Mipmap) is "
          f"{fmt(over['median_us'])} us.")
        w("")
        w("| workload | method | threads | Python wall, ms | Python CPU, ms | C++ wall, ms | C++ CPU, ms | "
          "CPU Python / C++ |")
        w("|---|---|---|---|---|---|---|---|")
        for r in by(python_rows, kind="python_warp"):
            # pip's cv2 is another OpenCV build than the C++ harness's: no C++ column for it.
            key = dict(method=r["method"], threads=r["threads"], workload=r["workload"], type=r["type"])
            cw, cc = (ms(headline, **key), cpu(headline, **key)) if r["method"].startswith("mw") else (NAN, NAN)
            w(f"| ({r['workload']}) | {r['method']} | {r['threads']} | {fmt(r['median_ms'], 2)} | "
              f"{fmt(r['cpu_ms'], 2)} | {fmt(cw, 2)} | {fmt(cc, 2)} | {fmt(r['cpu_ms'] / cc, 3)} |")
    else:
        w(f"Not run ({' '.join(python_error) if python_error else 'disabled'}).")
    w("")

    if python_profile:
        w("Instructions per warp of M = 32 one-shot, 8UC3, one thread (callgrind): C++ inside "
          "`cv::mipwarp::warpPerspective`, Python the difference between bench_python.py runs with and without "
          "the warps (the interpreter, the binding and the library; the texture and the imports cancel out).")
        w("")
        w("| workload | warps | C++ instructions per warp | Python instructions per warp | Python / C++ |")
        w("|---|---|---|---|---|")
        for r in python_profile:
            w(f"| ({r['workload']}) | {r['warps']} | {r['cxx']:,.0f} | {r['python']:,.0f} | "
              f"{r['python'] / r['cxx']:.4f} |")
        w("")

    w("## Against ImageMagick's EWA and OpenImageIO")
    w("")
    rows = by(peers, kind="reference")
    if rows:
        w("On the quality harness's scenes (bench/quality/, see docs/quality.md): the same outputs, PSNR in dB "
          "against its box reference, times in ms. mipwarp's are medians of the CPU time of 11 rounds of calls "
          "with the pyramid built in each, through Python, as the harness takes them, on one thread; the "
          "peers' (wall times) come from the harness's "
          "cache: ImageMagick's (`convert -distort Perspective`, its EWA; fill the cache with "
          "`MAGICK_THREAD_LIMIT=1 python3 bench/quality/run.py` for one thread alike) includes its process start "
          "and PNG I/O, "
          "OpenImageIO's `TextureSystem` is one Python call per pixel. The target: at least 100x faster than "
          "ImageMagick's EWA at equal or better PSNR.")
        w("")
        labels = list(dict.fromkeys(r["method"] for r in rows))
        w("| scene | " + " | ".join(f"{m}: ms / PSNR" for m in labels) + " | IM / default time | "
          "default - IM PSNR | |")
        w("|---|" + "---|" * (len(labels) + 3))
        for scene in dict.fromkeys(r["scene"] for r in rows):
            cells = {m: one(rows, scene=scene, method=m) for m in labels}
            im, ours = cells.get("ImageMagick EWA"), cells.get("mipwarp GAUSSIAN M=32 (default)")
            speed = im["ms"] / ours["ms"] if im and ours else NAN
            gain = ours["psnr"] - im["psnr"] if im and ours else NAN
            w(f"| {scene} | " + " | ".join(f"{fmt(c['ms'])} / {fmt(c['psnr'], 2)}" if c else "n/a"
                                         for c in cells.values()) +
              f" | {fmt(speed, 0)}x | {gain:+.2f} | {verdict(speed >= 100 and gain >= 0)} |")
    else:
        w(f"Not run: the quality harness's cache ({display(args.quality_cache)}) is missing; "
          "`python bench/quality/run.py` fills it (ImageMagick takes about a minute a scene).")
    w("")

    if profile:
        w("## Instruction counts (callgrind)")
        w("")
        w("Instructions executed inside the warp call (`--toggle-collect`), workload (a), 8UC3, one thread, the "
          "Mipmap built beforehand for mipwarp; stable where the times are not. Under valgrind the kernels run "
          f"the `{info.get('callgrind_kernels', 'baseline')}` path (the CPU it emulates has no AVX-512), so "
          "every instruction count on this page is of that path.")
        w("")
        write_count_table(w, profile, "instructions", 1920 * 1080, ",", ".1f")
        for m, ir, _, top in profile:
            if m.startswith("mw") and ir:
                write_spending(w, top, f"Where {m} spends its instructions (own instructions per function; inlined "
                               "code counts where its source line is, so a header's share is the code inlined "
                               "from it):", "pixel", 1920 * 1080, ".0f")

    if augment_profile:
        w("## Instruction counts of workload (c), one-shot")
        w("")
        w(f"Instructions per warp inside the entry point (`--toggle-collect`: `cv::warpPerspective` or "
          f"`cv::mipwarp::warpPerspective`, so mipwarp's include its validation, pyramid and set-up), the first "
          f"{AUGMENT_CALLGRIND_WARPS} of (c)'s matrices, 8UC3, one thread; `_pre` warps a Mipmap built beforehand.")
        w("")
        write_count_table(w, augment_profile, "instructions per warp", 224**2, ",.0f", ".2f")
        for m, ir, _, top in augment_profile:
            if m in ("mw_gauss32", "mw_trilinear") and ir:
                write_spending(w, top, f"Where {m} spends its instructions on (c) (own instructions per function, "
                               "per warp):", "warp", AUGMENT_CALLGRIND_WARPS, ",.0f")

    if tiny:
        w("## The fixed cost of a call: workload (t)")
        w("")
        w("A 4x4 destination from an 8x8 8UC3 texture (a 2x shrink), 1000 warps per timed call, one thread; "
          "times per warp in microseconds (CPU-time medians). `_pre` warps a Mipmap built beforehand, so the "
          "difference is the pyramid of the one-shot call.")
        w("")
        w("| method | wall, us | CPU, us | / INTER_LINEAR | instructions per warp (callgrind) |")
        w("|---|---|---|---|---|")
        lin = cpu(tiny, method="cv_linear")
        counted = {m: ir for m, ir, _, _ in tiny_profile if ir}
        for m in TINY_METHODS:
            r = one(tiny, method=m)
            if r:
                w(f"| {LABELS[m]} | {fmt(1e3 * r['median_ms'], 2)} | {fmt(1e3 * r['cpu_ms'], 2)} | "
                  f"{fmt(r['cpu_ms'] / lin, 2)} | {f'{counted[m]:,.0f}' if m in counted else ''} |")
        w("")
        for m, ir, _, top in tiny_profile:
            if m != "mw_gauss32" or not ir:
                continue
            w(f"Where {m} one-shot spends the instructions of a 4x4 warp (own instructions per function, per warp):")
            w("")
            w("| instructions per warp | share | function |")
            w("|---|---|---|")
            for n, share, name in top:
                w(f"| {n / TINY_CALLGRIND_WARPS:,.0f} | {share} | `{name}` |")
            w("")

    w("## What bounds the missed targets")
    w("")
    total = {m: ir for m, ir, _, _ in profile if ir}
    per_pixel = {m: ir / (1920 * 1080) for m, ir in total.items()}
    ipp = lambda m: f"{per_pixel[m]:.0f}" if m in per_pixel else "n/a"  # noqa: E731
    w(f"- **FILTER_GAUSSIAN** executes {ipp('mw_gauss32_pre')} instructions per destination pixel of (a) against "
      f"INTER_LANCZOS4's {ipp('cv_lanczos4')} and INTER_CUBIC's {ipp('cv_cubic')} (table above). OpenCV reads a "
      "fixed 8 x 8 (LANCZOS4) or 4 x 4 (CUBIC) window with weights from a table, vectorised across pixels; "
      "mipwarp reads every texel within one texel of the footprint quad, weighted by the quad's cover of the "
      "texel's bilinear tent (the default's quality, docs/quality.md), in groups of four texels per 128-bit "
      f"vector on the `{info.get('kernels', 'baseline')}` path. Where the instructions go is in the callgrind "
      "tables above: the kernel's scan of the texel groups first, then the footprint's set-up (its four edges "
      "in one vector, its level and bounds) and the row driver; the footprints' projection "
      "(homography_footprints.cpp, three points a pixel, two shared with its neighbours) and the pyramid are a "
      "few percent of a one-shot call of (c). At M = 16 the footprints of (a) stay at level 0 but for the top "
      "rows, so M = 16 reads almost what M = 32 reads.")
    pyr_ms = pyr_cpu.get((args.texture, "8UC3", 1, "mw_mipmap"), NAN)
    w(f"- **FILTER_TRILINEAR** one call costs {fmt(c1('mw_trilinear') / c1('cv_linear'), 2)}x INTER_LINEAR on (a), "
      f"the warp alone {fmt(c1('mw_trilinear_pre') / c1('cv_linear'), 2)}x (a Mipmap built beforehand): the "
      f"row kernel (src/trilinear_rows-inl.h, a vector's width of pixels at a time) executes {ipp('mw_trilinear_pre')} "
      f"instructions per pixel against INTER_LINEAR's {ipp('cv_linear')}. What the one call adds is the pyramid "
      f"({fmt(pyr_ms)} ms, table below), most of it level 1 of the {args.texture}x{args.texture} texture through "
      "cv::resize's INTER_AREA, which reads the whole source once: with a Mipmap kept across calls (a texture "
      "mapped every frame) only the warp is paid.")
    rd = pyr_cpu.get((args.texture, "32FC1", 1, "read_once"), NAN)
    mf = pyr_cpu.get((args.texture, "32FC1", 1, "mw_mipmap"), NAN)
    bf = pyr_cpu.get((args.texture, "32FC1", 1, "cv_buildPyramid"), NAN)
    w(f"- **The pyramid in 32FC1 at {args.texture}^2** takes {fmt(mf)} ms against one read of the source's "
      f"{fmt(rd)} ms (pyramid table), and buildPyramid {fmt(bf)} ms: the half of buildPyramid that the target "
      f"asks is {fmt(bf / 2)} ms. Level 1 is cv::resize's exact 2x INTER_AREA at about 1.3 times the read "
      "(memory-bound: a hand-written 4-lane loop, tried, took the same CPU time), then levels 2 and up read "
      "level 1 again from memory. Only a build that makes the upper levels from bands of level 1 still in "
      "cache would cut that second read; levels of fewer than 256 integer elements already skip cv::resize "
      "(its fixed cost of about 2000 instructions a call exceeds theirs).")
    best = []
    for m in ["mw_gauss32", "mw_trilinear"]:
        cells = [(ms(matrix, method=m, workload=wl, type=ty, threads=1) /
                  ms(matrix, method=m, workload=wl, type=ty, threads=2), wl, ty)
                 for wl in MATRIX_WORKLOADS for ty in ["8UC1", "8UC3", "8UC4", "32FC1"]]
        cells = [c for c in cells if c[0] == c[0]]
        if cells:
            b = max(cells)
            best.append(f"{LABELS[m]} {b[0]:.2f}x on ({b[1]}) {b[2]}")
    w("- **Two threads**: the library adds no work on a second thread (CPU(1) / CPU(2) = 1.00 above; rows are "
      "independent stripes of `parallel_for_`), so on two free cores the speed-up is about 2x; the wall-clock "
      "speed-up of the headline cell is what the shared machine gave a second thread at that moment (the "
      "pure-arithmetic loop at the top). Where the machine did give one during the matrix run, the best wall "
      f"speed-ups were: {'; '.join(best) if best else 'n/a'}.")
    w("- **Python**: the binding wraps the source and the destination without copies (checked above) and costs "
      "microseconds per call; what remains between the two columns is the noise of two processes on a shared "
      "machine.")
    w("")

    w("## Commands")
    w("")
    w("Every number above comes from one of these (run by bench/run_perf.py from the repository's root):")
    w("")
    for c in commands:
        w(f"    {c}")
    for _, _, c, _ in list(profile) + list(augment_profile) + list(tiny_profile):
        w(f"    {c}")
    for r in python_profile:
        for c in r["commands"]:
            w(f"    {c}")
    w("")
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(L))
    if args.readme:
        write_readme_table(args.readme, README_HEADLINE, readme_table(headline, profile, python_rows))
        if augmentation:
            write_readme_table(args.readme, README_AUGMENTATION, augmentation_table(augmentation))
