# The benchmarks: programs of their own that measure and never assert time.
# mipwarp_bench times mipwarp beside cv::warpPerspective and cv::buildPyramid
# from the same OpenCV build, in one process; run_perf.py drives it.
add_executable(mipwarp_bench bench_warp.cpp)
target_link_libraries(mipwarp_bench PRIVATE mipwarp)
target_compile_options(mipwarp_bench PRIVATE -Wall -Wextra)
