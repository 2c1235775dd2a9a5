// The per-build part of the library: the row driver, the filters and their
// kernels, written once and compiled once per instruction set by Highway's
// hwy/foreach_target.h (warp_kernels.cpp and kernels_*.cpp), each build in a namespace of its
// own, HWY_NAMESPACE, so that their inline helpers never meet (the
// one-definition rule). Highway is used for its headers alone: the build is
// picked by chooseKernels (docs/architecture.md), so no libhwy is linked.
//
// A per-build header is named x-inl.h, as Highway's own are, so that a
// reader sees that it is compiled once per build; it guards itself so that
// it opens once per build, and puts its code between MIPWARP_SIMD_BEGIN and
// MIPWARP_SIMD_END:
//   #if defined(MIPWARP_X_INL_H) == defined(HWY_TARGET_TOGGLE)
//   #ifdef MIPWARP_X_INL_H
//   #undef MIPWARP_X_INL_H
//   #else
//   #define MIPWARP_X_INL_H
//   #endif
//   MIPWARP_SIMD_BEGIN ... MIPWARP_SIMD_END
//   #endif
// Its vectors are Highway's ops alone. What it includes from outside that
// part (OpenCV, GLM, the common .hpp headers, other -inl.h headers)
// it includes before the guard.

// Once per build: Highway's ops for the target being compiled.
#include <hwy/highway.h>

#ifndef MIPWARP_SIMD_BUILD_HPP
#define MIPWARP_SIMD_BUILD_HPP

//! The build's namespace (N_SCALAR, N_SSE4, N_AVX2, N_AVX3 on x86-64; N_SCALAR, N_NEON on aarch64).
#define MIPWARP_SIMD HWY_NAMESPACE

//! Opens and closes cv::mipwarp::MIPWARP_SIMD, compiled for the build's
//! target (HWY_BEFORE_NAMESPACE sets its instruction set).
#define MIPWARP_SIMD_BEGIN \
    HWY_BEFORE_NAMESPACE(); \
    namespace cv {         \
    namespace mipwarp {    \
    namespace MIPWARP_SIMD {
#define MIPWARP_SIMD_END \
    }                    \
    }                    \
    }                    \
    HWY_AFTER_NAMESPACE();

#endif
