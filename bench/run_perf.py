"""Regenerates docs/performance.md and the README's table: mipwarp's speed beside OpenCV's warps.

    python3 bench/run_perf.py [--build build] [--out docs/performance.md] [--reps 5] [--quick]

Runs the C++ harness (build/bench/mipwarp_bench, built with the library), the
Python one (bench/bench_python.py, if `import mipwarp` works), callgrind
instruction counts (if valgrind is installed) and writes the tables with the
command behind every number, and the headline table into README.md between
its markers. Timings on a shared machine are noisy: the ratios
are taken within one process from interleaved runs, and the instruction
counts are the stable measure of the library's own code.
"""
import argparse
import datetime
import json
import os
import re
import shlex
import shutil
import subprocess
import sys

from perf_report import (AUGMENT_CALLGRIND_WARPS, AUGMENT_TEXTURE, HERE, MATRIX_METHODS, MATRIX_WORKLOADS, ROOT,
                         TARGET_METHODS, TINY_CALLGRIND_WARPS, TINY_METHODS, cpu_model, display, write_report)


class Runner:
    """Runs commands, keeps their JSON lines and the command lines for the report."""

    def __init__(self, env=None):
        self.commands = []
        self.env = env

    def json_lines(self, cmd, **kw):
        shown = " ".join(shlex.quote(display(c)) for c in cmd)
        self.commands.append(shown)
        print("+", shown, file=sys.stderr, flush=True)
        out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=self.env, **kw).stdout
        return [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def callgrind_ir(exe, method, texture, pattern, workload="a", count=0):
    """Instructions executed inside `pattern` (a function glob) for one call (of the first `count` matrices)."""
    out = os.path.join("/tmp", f"mipwarp_callgrind_{workload}_{method}.out")
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", f"--toggle-collect={pattern}",
           exe, "--texture", str(texture), "--workloads", workload, "--types", "8UC3", "--threads", "1", "--reps",
           "1", "--warmup", "0", "--methods", method] + (["--count", str(count)] if count else [])
    log = subprocess.run(cmd, check=True, capture_output=True, text=True).stderr
    shown = " ".join(shlex.quote(display(c)) for c in cmd)
    total = next((int(line.split(":")[-1].strip()) for line in log.splitlines() if "Collected :" in line), None)
    return total, shown, top_functions(out)


def valgrind_kernels(exe):
    """The kernels' path that the CPU valgrind emulates runs (it reports no AVX-512): one warp of (t) under it."""
    out = subprocess.run(["valgrind", "--tool=none", exe, "--workloads", "t", "--count", "1", "--reps", "1",
                          "--warmup", "0", "--threads", "1", "--methods", "cv_linear"], check=True,
                         capture_output=True, text=True).stdout
    return next(json.loads(line)["kernels"] for line in out.splitlines() if line.startswith("{"))


def python_callgrind_ir(exe, workload, method, warps):
    """Instructions that `warps` calls of `method` take through Python (the interpreter, the binding and the
    library), as the difference between two runs of bench_python.py --once under callgrind, with and without
    the method; and the two commands."""
    def total(methods):
        cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable,
               os.path.join(HERE, "bench_python.py"), "--bench-exe", exe, "--texture", "4096", "--workloads",
               workload, "--types", "8UC3", "--threads", "1", "--methods", methods, "--once", str(warps)]
        log = subprocess.run(cmd, check=True, capture_output=True, text=True).stderr
        ir = next(int(line.split(":")[-1].strip()) for line in log.splitlines() if "Collected :" in line)
        return ir, " ".join(shlex.quote(display(c)) for c in cmd)

    (with_ir, with_cmd), (without_ir, without_cmd) = total(method), total("")
    return (with_ir - without_ir) / warps, [with_cmd, without_cmd]


def top_functions(path, count=10):
    """The functions with the most instructions of their own, from callgrind_annotate: (Ir, share, name)."""
    text = subprocess.run(["callgrind_annotate", "--inclusive=no", path], check=True, capture_output=True,
                          text=True).stdout
    rows = []
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+) \(\s*([\d.]+%)\)\s+(\S.*)$", line)
        if m and "PROGRAM TOTALS" not in line:
            rows.append((int(m.group(1).replace(",", "")), m.group(2), short(m.group(3).split(" [")[0])))
    return rows[:count]


def short(name):
    """file: function, without namespaces, template arguments and parameters, for a table cell."""
    file, _, func = name.partition(":")
    func = func.replace("(anonymous namespace)::", "").replace("cv::mipwarp::", "")
    depth, plain = 0, ""
    for ch in func:  # drop <...>, then the parameter list
        depth += ch == "<"
        if depth == 0:
            plain += ch
        depth -= ch == ">"
    call = plain.find("operator()")
    plain = plain[:call + len("operator()")] if call >= 0 else plain.split("(")[0]
    # Without debug information callgrind knows no file ("???").
    return plain if file == "???" else f"{os.path.basename(file)}: {plain}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "performance.md"))
    ap.add_argument("--texture", type=int, default=4096)
    ap.add_argument("--reps", type=int, default=5, help="repetitions of the target cells (a) and (b)")
    ap.add_argument("--augment-reps", type=int, default=3,
                    help="repetitions of the target cells of (c), each a call of its 200 warps")
    ap.add_argument("--matrix-reps", type=int, default=3, help="repetitions of every other cell")
    ap.add_argument("--augmentation-reps", type=int, default=15,
                    help="rounds of the augmentation set (bench/augmentation/run.py --repeats)")
    ap.add_argument("--quick", action="store_true", help="the targets, pyramid and memory only")
    ap.add_argument("--no-python", action="store_true")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--raw", default=os.path.join(ROOT, "docs", "performance.json"),
                    help="where the measurements are kept, for --render")
    ap.add_argument("--render", action="store_true", help="rewrite the page from --raw without measuring")
    ap.add_argument("--readme", default=os.path.join(ROOT, "README.md"),
                    help="README whose headline table (between its markers) is rewritten; '' for none")
    ap.add_argument("--quality-cache", default=os.path.join(ROOT, ".cache", "quality"),
                    help="the quality harness's cache (python bench/quality/run.py), with the peers' outputs")
    args = ap.parse_args()

    if args.render:
        with open(args.raw) as f:
            write_report(args, **json.load(f))
        print("wrote", display(args.out), "and the README's table", file=sys.stderr)
        return
    exe = os.path.join(args.build, "bench", "mipwarp_bench")
    run = Runner()
    common = ["--texture", str(args.texture)]
    info = run.json_lines([exe, "--info"])[0]
    info["measured_utc"] = f"{datetime.datetime.utcnow():%Y-%m-%d %H:%M}"
    info["cpu"] = cpu_model()

    # The targets' cells: every method in one process per workload group, both thread counts; EWA beside
    # the default on one thread (its own rows, after the others: `one` finds those first); TRILINEAR in 32FC1.
    headline = []
    for workloads, reps in [("a,b", args.reps), ("c", args.augment_reps)]:
        cell = [exe, *common, "--workloads", workloads, "--reps", str(reps)]
        headline += run.json_lines(cell + ["--types", "8UC3", "--threads", "1,2", "--methods",
                                           ",".join(TARGET_METHODS)])
        headline += run.json_lines(cell + ["--types", "32FC1", "--threads", "1", "--methods",
                                           "cv_linear,mw_trilinear,mw_trilinear_pre"])
    for workloads, reps in [("a,b", args.reps), ("c", args.augment_reps)]:
        headline += [dict(r, set="ewa") for r in run.json_lines(
            [exe, *common, "--workloads", workloads, "--reps", str(reps), "--types", "8UC3", "--threads", "1",
             "--methods", "mw_gauss32,mw_ewa"])]
    matrix = []
    if not args.quick:
        matrix = run.json_lines([exe, *common, "--workloads", ",".join(MATRIX_WORKLOADS), "--types",
                                 "8UC1,8UC3,8UC4,32FC1", "--threads", "1,2", "--reps", str(args.matrix_reps),
                                 "--methods", ",".join(MATRIX_METHODS)])
    pyramid = []
    for texture, types in [(args.texture, "8UC1,8UC3,8UC4,32FC1"), (AUGMENT_TEXTURE, "8UC3,32FC1")]:
        pyramid += run.json_lines([exe, "--texture", str(texture), "--pyramid", "--types", types, "--threads",
                                   "1,2", "--reps", str(args.reps if texture > AUGMENT_TEXTURE else 50)])
    tiny = run.json_lines([exe, "--workloads", "t", "--types", "8UC3", "--threads", "1", "--reps",
                           str(args.augment_reps), "--methods", ",".join(TINY_METHODS)])
    memory = []
    for method in ["mw_mipmap", "cv_buildPyramid", "cv_linear", "cv_lanczos4", "mw_gauss32", "mw_trilinear"]:
        memory += run.json_lines([exe, *common, "--memory", method, "--workloads", "a", "--types", "8UC3",
                                  "--threads", "1"])

    python_rows, python_error = [], None
    if not args.no_python:
        try:
            bench_python = [sys.executable, os.path.join(HERE, "bench_python.py"), "--bench-exe", exe, *common,
                            "--types", "8UC3"]
            python_rows = run.json_lines(bench_python + ["--workloads", "a", "--threads", "1,2", "--reps",
                                                         str(args.reps)])
            python_rows += [r for r in run.json_lines(
                bench_python + ["--workloads", "b,c", "--threads", "1", "--reps", str(args.augment_reps),
                                "--methods", "cv_linear,mw_gauss32,mw_trilinear"]) if r["kind"] == "python_warp"]
        except subprocess.CalledProcessError as e:
            python_error = (e.stderr or "").strip().splitlines()[-1:] or ["failed"]

    profile, augment_profile, tiny_profile, python_profile = [], [], [], []
    if not args.no_callgrind and shutil.which("valgrind"):
        info["callgrind_kernels"] = valgrind_kernels(exe)
        for method, pattern in [("cv_linear", "cv::warpPerspective*"), ("cv_cubic", "cv::warpPerspective*"),
                                ("cv_lanczos4", "cv::warpPerspective*"),
                                ("mw_gauss16_pre", "cv::mipwarp::renderWarp*"),
                                ("mw_gauss32_pre", "cv::mipwarp::renderWarp*"),
                                ("mw_trilinear_pre", "cv::mipwarp::renderWarp*")]:
            profile.append((method, *callgrind_ir(exe, method, args.texture, pattern)))
        # Workload (c) one-shot, as a user calls it: the whole entry point, pyramid and validation included.
        for method in ["cv_linear", "cv_cubic", "cv_lanczos4", "mw_gauss32", "mw_gauss16", "mw_trilinear",
                       "mw_gauss32_pre", "mw_trilinear_pre"]:
            pattern = "cv::warpPerspective*" if method.startswith("cv") else "cv::mipwarp::warpPerspective*"
            ir, shown, top = callgrind_ir(exe, method, args.texture, pattern, "c", AUGMENT_CALLGRIND_WARPS)
            augment_profile.append((method, ir and ir / AUGMENT_CALLGRIND_WARPS, shown, top))
        # The Python call against the C++ one, M = 32 one-shot, in instructions per warp.
        if not args.no_python:
            for wl, warps in [("a", 1), ("b", 1), ("c", 5)]:
                cxx, cxx_cmd, _ = callgrind_ir(exe, "mw_gauss32", args.texture, "cv::mipwarp::warpPerspective*",
                                               wl, warps)
                py, py_cmds = python_callgrind_ir(exe, wl, "mw_gauss32", warps)
                python_profile.append(dict(workload=wl, warps=warps, cxx=cxx / warps, python=py,
                                           commands=[cxx_cmd] + py_cmds))
        # Workload (t): what a call costs beyond its 16 pixels.
        for method in ["cv_linear", "cv_cubic", "mw_gauss32", "mw_gauss32_pre", "mw_trilinear_pre"]:
            pattern = "cv::warpPerspective*" if method.startswith("cv") else "cv::mipwarp::warpPerspective*"
            ir, shown, top = callgrind_ir(exe, method, 8, pattern, "t", TINY_CALLGRIND_WARPS)
            tiny_profile.append((method, ir and ir / TINY_CALLGRIND_WARPS, shown, top))
    augmentation = []
    if not args.no_python:
        # The augmentation set against pip's cv2 in one process (bench/augmentation/run.py).
        augmentation = run.json_lines([sys.executable, os.path.join(HERE, "augmentation", "run.py"), "--json-lines",
                                       "--repeats", str(args.augmentation_reps)])
    peers = []
    if not args.no_python and os.path.isdir(args.quality_cache):
        try:
            peers = run.json_lines([sys.executable, os.path.join(HERE, "bench_reference.py"), "--cache",
                                    args.quality_cache])
        except subprocess.CalledProcessError as e:
            print("bench_reference.py failed:", (e.stderr or "").strip()[-300:], file=sys.stderr)
    measured = dict(info=info, headline=headline, matrix=matrix, pyramid=pyramid, memory=memory,
                    python_rows=python_rows, python_error=python_error, profile=profile,
                    augment_profile=augment_profile, tiny=tiny, tiny_profile=tiny_profile,
                    python_profile=python_profile, peers=peers, augmentation=augmentation, commands=run.commands)
    os.makedirs(os.path.dirname(args.raw), exist_ok=True)
    with open(args.raw, "w") as f:
        json.dump(measured, f, indent=1)
    write_report(args, **measured)
    print("wrote", display(args.out), display(args.raw), "and the README's table", file=sys.stderr)



if __name__ == "__main__":
    main()
