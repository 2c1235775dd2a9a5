// The per-build part of the library: the row driver, the filters and their
// kernels, written once and compiled once per instruction set, each build in
// a namespace of its own so that their inline helpers never meet (the
// one-definition rule). Only the baseline build exists; Highway's
// hwy/foreach_target.h turns on more (docs/architecture.md).
//
// A per-build header guards itself so that it opens once per build, and puts
// its code between MIPWARP_SIMD_BEGIN and MIPWARP_SIMD_END:
//   #if defined(MIPWARP_X_HPP) == defined(MIPWARP_SIMD_TOGGLE)
//   #ifdef MIPWARP_X_HPP
//   #undef MIPWARP_X_HPP
//   #else
//   #define MIPWARP_X_HPP
//   #endif
//   MIPWARP_SIMD_BEGIN ... MIPWARP_SIMD_END
//   #endif
// What it includes from outside that part (OpenCV, GLM, the common headers)
// it includes before the guard.
#ifndef MIPWARP_SIMD_BUILD_HPP
#define MIPWARP_SIMD_BUILD_HPP

//! The build's namespace (HWY_NAMESPACE with Highway) and its name.
#define MIPWARP_SIMD baseline
#define MIPWARP_SIMD_NAME "baseline"

//! Opens and closes cv::mipwarp::MIPWARP_SIMD (with Highway, also
//! HWY_BEFORE_NAMESPACE() and HWY_AFTER_NAMESPACE(), which compile it for the target).
#define MIPWARP_SIMD_BEGIN \
    namespace cv {         \
    namespace mipwarp {    \
    namespace MIPWARP_SIMD {
#define MIPWARP_SIMD_END \
    }                    \
    }                    \
    }

// MIPWARP_SIMD_TOGGLE, defined by Highway as HWY_TARGET_TOGGLE, flips between
// builds; left undefined, the per-build guards are plain include guards.

#endif
