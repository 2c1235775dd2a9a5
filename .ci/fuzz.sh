#!/usr/bin/env bash
# Builds tests/fuzz/fuzz_warp with clang's libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer, and fuzzes for a fixed time (the first argument,
# 60 seconds by default) starting from the committed seeds. A crash, a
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
"$dir/tests/fuzz/fuzz_warp" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$dir/artifacts/" "$work" "$root/tests/fuzz/seeds"
