// FILTER_GAUSSIAN's kernels (the paper's filter, the default), compiled once
// per build by Highway's foreach_target.h: the row driver through it, its
// probes, and the tent-cover row probe (kernel_builds.hpp's KernelProbes).
#include "kernel_targets.hpp"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels_gaussian.cpp"
#include <hwy/foreach_target.h>

#include "filter_gaussian-inl.h"
#include "warp_rows-inl.h"

MIPWARP_SIMD_BEGIN

const FilterKernels kGaussianKernels = {&runWith<GaussianFilter>, &levelsReadWith<GaussianFilter>,
                                        &blocksAndRowsWith<GaussianFilter>, &lanesWith<GaussianFilter>};

bool probeCoverageRow(const Quad& q, float v, int u0, int stride, int n, const WeightTable& profile, float* fast,
                      float* reference) {
    EdgeCoverage<float> edges;
    if (!edges.build(q)) return false;
    edges.weightRow(v, u0, stride, n, profile, fast);
    weightRowOneByOne(edges, v, u0, stride, n, profile, reference);
    return true;
}

MIPWARP_SIMD_END
