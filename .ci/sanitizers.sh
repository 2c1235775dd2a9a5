#!/usr/bin/env bash
# The C++ test suite under the sanitizers, each in a build directory of its own:
#   asan  AddressSanitizer + UndefinedBehaviorSanitizer (any report fails), the whole suite;
#   tsan  ThreadSanitizer, the test where many threads warp one shared Mipmap.
# Usage: .ci/sanitizers.sh [asan] [tsan]   (both by default)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${MIPWARP_JOBS:-2}
steps=("$@")
[ ${#steps[@]} -gt 0 ] || steps=(asan tsan)

configure_and_build() { # dir, sanitizer flags, [target]
  cmake -S "$root" -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DMIPWARP_BUILD_SAMPLES=OFF -DMIPWARP_BUILD_BENCH=OFF -DMIPWARP_BUILD_PYTHON=OFF \
    -DCMAKE_CXX_FLAGS="$2 -fno-omit-frame-pointer" >/dev/null
  cmake --build "$1" -j "$jobs" ${3:+--target "$3"}
}

for step in "${steps[@]}"; do
  case "$step" in
  asan)
    dir="$root/build-asan"
    # allocator_may_return_null: the bad-input matrix asks for a 2 TiB
    # destination and expects the library's own error, not ASan's abort.
    export ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1:abort_on_error=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    configure_and_build "$dir" "-fsanitize=address,undefined -fno-sanitize-recover=undefined"
    # Consumer.* build a project against the installed (or the build tree's)
    # static library without the sanitizer runtimes, so they cannot link here;
    # they check the package rules, which the plain build's ctest covers.
    ctest --test-dir "$dir" --output-on-failure -j "$jobs" -E '^Consumer\.'
    ;;
  tsan)
    dir="$root/build-tsan"
    # Debian's OpenCV runs parallel_for_ on TBB, which is not instrumented:
    # TSan cannot see that parallel_for_ waits for its tasks and reports the
    # caller freeing what the workers read. Suppressing every race that a TBB
    # worker takes part in would hide real ones in the row kernels too, so
    # the SerialPool case keeps OpenCV's pool serial (cv::setNumThreads(1)) and
    # the threads are the test's own std::threads, all instrumented. No suppressions.
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
    configure_and_build "$dir" "-fsanitize=thread" mipwarp_test
    "$dir/tests/mipwarp_test" --gtest_filter='*ReliabilityConcurrency.*/SerialPool'
    ;;
  *) echo "unknown step $step (asan or tsan)" >&2; exit 2 ;;
  esac
done
