"""mipwarp.warpPerspective beside cv2.warpPerspective, in one Python process.

The workloads' matrices come from the C++ harness (`mipwarp_bench --matrices`),
so both harnesses time the same warps; like it, the methods of one cell run
interleaved and the medians are taken over repetitions after a warm-up.
Prints one JSON object per line, for run_perf.py.

    python3 bench/bench_python.py --bench-exe build/bench/mipwarp_bench \
        [--workloads a] [--types 8UC3] [--threads 1,2] [--reps 5]

Note that pip's cv2 is its own OpenCV build (its version is printed), not the
one mipwarp links; the thread counts of both are set (cv2.setNumThreads and
mipwarp.setNumThreads, which sets the pool of mipwarp's OpenCV).
"""

import argparse
import json
import statistics
import subprocess
import time

import cv2
import numpy as np

import mipwarp

TYPES = {"8UC1": (np.uint8, 1), "8UC3": (np.uint8, 3), "8UC4": (np.uint8, 4), "32FC1": (np.float32, 1)}


def texture(n, type_name):
    """bench::makeTexture's texture to the bit (cv::RNG(12345), uniform), so that both harnesses warp the same."""
    dtype, cn = TYPES[type_name]
    out = np.empty((n, n) if cn == 1 else (n, n, cn), dtype)
    cv2.setRNGSeed(12345)
    cv2.randu(out, (0,) * cn, (256 if dtype == np.uint8 else 1.0,) * cn)
    return out


def methods(src, pyramid, Ms, dsize, dst):
    """Each method warps with every matrix of the workload in turn, as the C++ harness's call does."""
    flags = cv2.WARP_INVERSE_MAP
    border = cv2.BORDER_REPLICATE

    def cv_warp(interp):
        def run():
            for M in Ms:
                cv2.warpPerspective(src, M, dsize, dst=dst, flags=interp | flags, borderMode=border)
        return run

    def mw_warp(source, **kw):
        def run():
            for M in Ms:
                mipwarp.warpPerspective(source, M, dsize, dst=dst, flags=cv2.INTER_LINEAR | flags,
                                        borderMode=border, **kw)
        return run

    return {
        "cv_linear": cv_warp(cv2.INTER_LINEAR),
        "cv_cubic": cv_warp(cv2.INTER_CUBIC),
        "cv_lanczos4": cv_warp(cv2.INTER_LANCZOS4),
        "mw_gauss16": mw_warp(src, texels=16),
        "mw_gauss32": mw_warp(src, texels=32),
        "mw_gauss32_pre": mw_warp(pyramid, texels=32),
        "mw_trilinear": mw_warp(src, filter=mipwarp.FILTER_TRILINEAR),
    }


def measure(named, warmup, reps):
    """Wall and CPU (all threads) seconds of every call after the warm-up, as the C++ harness takes them."""
    times = {name: ([], []) for name in named}
    for r in range(warmup + reps):
        for name, run in named.items():
            t0, c0 = time.perf_counter(), time.process_time()
            run()
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            if r >= warmup:
                times[name][0].append(wall)
                times[name][1].append(cpu)
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench-exe", required=True)
    ap.add_argument("--texture", type=int, default=4096)
    ap.add_argument("--workloads", default="a")
    ap.add_argument("--types", default="8UC3")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--methods", default="", help="a comma-separated subset of the methods; all by default")
    ap.add_argument("--warmup", type=int, default=1)
    ap.add_argument("--once", type=int, default=0, metavar="N",
                    help="for callgrind: each method once over the workload's first N matrices, without warm-up, "
                         "checks or the call-overhead loop, printing nothing")
    args = ap.parse_args()

    out = subprocess.run([args.bench_exe, "--matrices", "--texture", str(args.texture), "--workloads",
                          args.workloads], check=True, capture_output=True, text=True).stdout
    matrices = [json.loads(line) for line in out.splitlines()]
    if args.once:
        cv2.setNumThreads(int(args.threads.split(",")[0]))
        mipwarp.setNumThreads(int(args.threads.split(",")[0]))
        for type_name in args.types.split(","):
            for m in matrices:
                src = texture(m["texture"], type_name)
                dsize = tuple(m["dsize"])
                dst = np.zeros((dsize[1], dsize[0]) + src.shape[2:], src.dtype)
                Ms = [np.array(M, dtype=np.float64).reshape(3, 3) for M in m["M"][:args.once]]
                named = methods(src, None, Ms, dsize, dst)
                for name in [n for n in args.methods.split(",") if n]:
                    named[name]()
        return
    print(json.dumps({"kind": "python_info", "cv2": cv2.__version__, "numpy": np.__version__,
                      "mipwarp": mipwarp.__version__}), flush=True)
    chosen = [m for m in args.methods.split(",") if m]
    for type_name in args.types.split(","):
        for m in matrices:
            src = texture(m["texture"], type_name)
            pyramid = mipwarp.Mipmap(src)
            Ms = [np.array(M, dtype=np.float64).reshape(3, 3) for M in m["M"]]
            dsize = tuple(m["dsize"])
            dst = np.zeros((dsize[1], dsize[0]) + src.shape[2:], src.dtype)
            # The result is dst itself: no copy of the output on the way back.
            same = np.shares_memory(mipwarp.warpPerspective(src, Ms[0], dsize, dst=dst), dst)
            named = methods(src, pyramid, Ms, dsize, dst)
            named = {k: v for k, v in named.items() if not chosen or k in chosen}
            for threads in args.threads.split(","):
                cv2.setNumThreads(int(threads))
                mipwarp.setNumThreads(int(threads))
                times = measure(named, args.warmup, args.reps)
                for name, (wall, cpu) in times.items():
                    per = 1e3 / len(Ms)  # ms per warp
                    print(json.dumps({"kind": "python_warp", "workload": m["workload"], "type": type_name,
                                      "threads": int(threads), "texture": m["texture"], "method": name,
                                      "median_ms": per * statistics.median(wall), "min_ms": per * min(wall),
                                      "cpu_ms": per * statistics.median(cpu), "reps": args.reps,
                                      "warps_per_call": len(Ms), "dst_returned_in_place": bool(same)}), flush=True)
        # The fixed cost of a call: a 1x1 destination.
        tiny = np.zeros((1, 1) + src.shape[2:], src.dtype)
        M = np.eye(3)
        pyramid = mipwarp.Mipmap(texture(8, type_name))
        t = measure({"call": lambda: mipwarp.warpPerspective(pyramid, M, (1, 1), dst=tiny)}, 10, 201)["call"][0]
        print(json.dumps({"kind": "python_call_overhead", "type": type_name, "median_us": 1e6 * statistics.median(t)}),
              flush=True)


if __name__ == "__main__":
    main()
