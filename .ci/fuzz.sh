#!/usr/bin/env bash
# Builds tests/fuzz/fuzz_warp with clang's libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer, and fuzzes for a fixed time (the first argument,
# 60 seconds by default; the SCALAR build half as long again) starting from the committed seeds. A crash, a
# sanitizer report, a hang (an input over 10 s) or a broken invariant stops it
# with a non-zero exit and leaves the input in build-fuzz/artifacts/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
dir="$root/build-fuzz"
CC=clang CXX=clang++ cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMIPWARP_BUILD_TESTS=OFF -DMIPWARP_BUILD_SAMPLES=OFF -DMIPWARP_BUILD_BENCH=OFF -DMIPWARP_BUILD_PYTHON=OFF \
  -DMIPWARP_BUILD_FUZZ=ON \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  >/dev/null
cmake --build "$dir" --target fuzz_warp -j "${MIPWARP_JOBS:-2}"

# New inputs go to a scratch corpus; the committed seeds are only read.
work="$dir/corpus"
mkdir -p "$work" "$dir/artifacts"
export ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The best build this CPU runs for the time given, then Highway's SCALAR
# build (MIPWARP_KERNELS) for half of it: its lanes are scalars, whose
# conversions of NaN or out-of-range floats are undefined behaviour that
# UBSan reports, where the vector builds' are defined.
for kernels in "" SCALAR; do
  budget=$seconds
  [ -z "$kernels" ] || budget=$(( (seconds + 1) / 2 ))
  echo "== fuzz_warp on the ${kernels:-best} build, ${budget} s"
  MIPWARP_KERNELS=$kernels "$dir/tests/fuzz/fuzz_warp" -max_total_time="$budget" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$dir/artifacts/" "$work" "$root/tests/fuzz/seeds"
done
