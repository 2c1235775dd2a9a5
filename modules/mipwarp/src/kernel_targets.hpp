// The instruction sets the kernels' builds are compiled for, set before
// hwy/foreach_target.h in every file compiled once per build
// (warp_kernels.cpp, kernels_gaussian.cpp, kernels_ewa.cpp,
// kernels_trilinear.cpp, kernels_pyramid.cpp), so that each compiles the same builds, whose
// entries the table of builds (warp_kernels.cpp) joins.
#ifndef MIPWARP_KERNEL_TARGETS_HPP
#define MIPWARP_KERNEL_TARGETS_HPP

// The builds: what Highway compiles (HWY_TARGETS), less SSSE3 (SSE4's twin)
// and AVX3_DL; on x86-64 SCALAR, SSE4, AVX2 and AVX3 (AVX-512 F/BW/DQ/VL), on
// aarch64 SCALAR and NEON. Every attainable target, the compiler's baseline
// included: SCALAR is the reference build on aarch64 too, where Highway's
// default would compile NEON (the baseline) alone. The SVE targets stay off:
// OpenCV 4.6 has no CV_CPU_* feature for SVE to check (kTargetChecks in
// warp_kernels.cpp), and SVE's vectors are sizeless, which the kernels'
// structs and arrays of vectors cannot hold (GCC 12: "member variables cannot
// have SVE type").
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL | HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128)
#endif
#ifndef HWY_COMPILE_ALL_ATTAINABLE
#define HWY_COMPILE_ALL_ATTAINABLE
#endif
// One fallback under every compiler: HWY_SCALAR, one lane. Highway 1.0.3
// makes it the fallback under GCC before 12.3 (Debian 12's 12.2), whose
// EMU128 is miscompiled (GCC bug 106322), and EMU128 under clang (.ci/fuzz.sh);
// SCALAR under both keeps one reference build, the one the golden record and
// the tests' oracles name, where EMU128 under GCC 12.2 is no choice.
#ifndef HWY_BROKEN_EMU128
#define HWY_BROKEN_EMU128 1
#endif

#endif
