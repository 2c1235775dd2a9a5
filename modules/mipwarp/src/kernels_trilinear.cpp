// FILTER_TRILINEAR's kernels, compiled once per build by Highway's
// foreach_target.h: the row driver through it (and its row kernel) and its
// probes (kernel_builds.hpp's KernelProbes).
#include "kernel_targets.hpp"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels_trilinear.cpp"
#include <hwy/foreach_target.h>

#include "filter_trilinear-inl.h"
#include "warp_rows-inl.h"

MIPWARP_SIMD_BEGIN

const FilterKernels kTrilinearKernels = {&runWith<TrilinearFilter>, &levelsReadWith<TrilinearFilter>, nullptr,
                                         nullptr};

void probeTrilinear(const Mipmap& pyramid, const FilterSetup& setup, int borderMode, const Quad* footprints,
                    int count, float* values, float* lambdas) {
    withFloatTexture(
        pyramid,
        [&](const auto& tex, auto t, auto cn) {
            constexpr int CN = decltype(cn)::value;
            const TrilinearFilter<decltype(t), CN> filter(tex, setup);
            for (int i = 0; i < count; ++i) {
                filter.apply(footprints[i], values + i * CN);
                lambdas[i] = lodJacobian(footprints[i]);
            }
        },
        borderMode);
}

MIPWARP_SIMD_END
