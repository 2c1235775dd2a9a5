# The libFuzzer target. .ci/fuzz.sh configures the whole build with clang and
# -fsanitize=fuzzer-no-link,address,undefined so the library is instrumented
# too; only this executable links libFuzzer's main.
add_executable(fuzz_warp fuzz_warp.cpp)
target_link_libraries(fuzz_warp PRIVATE mipwarp)
target_compile_options(fuzz_warp PRIVATE -fsanitize=fuzzer -Wall -Wextra)
target_link_options(fuzz_warp PRIVATE -fsanitize=fuzzer)
