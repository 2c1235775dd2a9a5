// The per-build part of the library: the row driver, the filters and their
// kernels, written once and compiled once per instruction set, each build in
// a namespace of its own so that their inline helpers never meet (the
// one-definition rule). Only the baseline build exists; Highway's
// hwy/foreach_target.h turns on more (docs/architecture.md): MIPWARP_SIMD
// becomes HWY_NAMESPACE and MIPWARP_SIMD_TOGGLE HWY_TARGET_TOGGLE.
//
// A per-build header guards itself so that it opens once per build:
//   #if defined(MIPWARP_X_HPP) == defined(MIPWARP_SIMD_TOGGLE)
//   #ifdef MIPWARP_X_HPP
//   #undef MIPWARP_X_HPP
//   #else
//   #define MIPWARP_X_HPP
//   #endif
// and puts its code in cv::mipwarp::MIPWARP_SIMD.
#ifndef MIPWARP_SIMD_BUILD_HPP
#define MIPWARP_SIMD_BUILD_HPP

#define MIPWARP_SIMD baseline

#endif
