// The pyramid's row of 2x2 means (pyramid_reduce-inl.h, for mipmap.cpp),
// compiled once per build by Highway's foreach_target.h.
#include "kernel_targets.hpp"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels_pyramid.cpp"
#include <hwy/foreach_target.h>

#include "kernel_entries-inl.h"
#include "pyramid_reduce-inl.h"

MIPWARP_SIMD_BEGIN

void reduceRow(int type, const uchar* top, const uchar* bottom, uchar* out, int n) {
    int done = 0;
#if HWY_TARGET != HWY_SCALAR
    done = reduce::reduceByVectors(type, top, bottom, out, n);
#endif
    const int cn = CV_MAT_CN(type);
    const auto rest = [&](auto t) {
        using T = decltype(t);
        reduce::reduceParents<T>((const T*)top, (const T*)bottom, (T*)out, cn, done, n);
    };
    withDepth(CV_MAT_DEPTH(type), rest);
}

MIPWARP_SIMD_END
