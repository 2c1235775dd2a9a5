# The benchmarks: programs of their own that measure and never assert time.
# mipwarp_bench times mipwarp beside cv::warpPerspective and cv::buildPyramid
# from the same OpenCV build, in one process; run_perf.py drives it.
add_executable(mipwarp_bench bench_warp.cpp)
target_link_libraries(mipwarp_bench PRIVATE mipwarp)
target_include_directories(mipwarp_bench PRIVATE ${PROJECT_SOURCE_DIR}/modules/mipwarp/src) # kernel_builds.hpp
target_compile_options(mipwarp_bench PRIVATE -Wall -Wextra)

# mipwarp_golden hashes a fixed corpus of warps against bench/golden/hashes.txt:
# the proof that a refactoring changed no output (docs/architecture.md).
add_executable(mipwarp_golden golden.cpp golden_record.cpp)
target_link_libraries(mipwarp_golden PRIVATE mipwarp)
target_include_directories(mipwarp_golden PRIVATE ${PROJECT_SOURCE_DIR}/modules/mipwarp/src)
target_compile_options(mipwarp_golden PRIVATE -Wall -Wextra)
# The no-change check in the test suite: each path against the record, a
# test per kernels' build (best first, as kernelBuilds() lists them; the
# builds this CPU lacks said and skipped) and one for INTER_NEAREST, so that
# CTest runs them side by side; Golden.EveryBuildHasATest fails where the
# library's builds are not these. The whole check is skipped on a CPU without
# AVX2, whose OpenCV rounds some sums otherwise (golden.cpp). aarch64 has a
# record of its own: its OpenCV rounds otherwise (golden.cpp).
if(MIPWARP_BUILD_TESTS)
  set(golden_record hashes.txt)
  set(golden_builds AVX3 AVX2 SSE4 SCALAR) # kernel_targets.hpp
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(golden_record hashes-aarch64.txt)
    set(golden_builds NEON SCALAR)
  endif()
  foreach(path IN LISTS golden_builds ITEMS nearest)
    add_test(NAME Golden.${path}MatchesTheRecord
      COMMAND mipwarp_golden --check ${CMAKE_CURRENT_SOURCE_DIR}/golden/${golden_record} --only ${path})
    set_tests_properties(Golden.${path}MatchesTheRecord PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
  endforeach()
  # A name of no build is an error that lists the builds (chooseKernels).
  list(JOIN golden_builds ", " golden_names)
  add_test(NAME Golden.EveryBuildHasATest COMMAND mipwarp_golden --list)
  set_tests_properties(Golden.EveryBuildHasATest PROPERTIES ENVIRONMENT MIPWARP_KERNELS=none
    PASS_REGULAR_EXPRESSION "the builds: ${golden_names} in function")
endif()

# mipwarp_micro: Google Benchmark's timings of per-call costs, the pyramid and
# workload (c), for quick before/after checks; built where libbenchmark-dev is.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(mipwarp_micro bench_micro.cpp)
  target_link_libraries(mipwarp_micro PRIVATE mipwarp benchmark::benchmark)
  target_compile_options(mipwarp_micro PRIVATE -Wall -Wextra)
endif()
