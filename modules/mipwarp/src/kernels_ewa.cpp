// FILTER_EWA's kernels, compiled once per build by Highway's
// foreach_target.h: the row driver through it and its probes
// (kernel_builds.hpp's KernelProbes).
#include "kernel_targets.hpp"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "kernels_ewa.cpp"
#include <hwy/foreach_target.h>

#include "filter_ewa-inl.h"
#include "warp_rows-inl.h"

MIPWARP_SIMD_BEGIN

const FilterKernels kEwaKernels = {&runWith<EwaFilter>, &levelsReadWith<EwaFilter>, &blocksAndRowsWith<EwaFilter>,
                                   &lanesWith<EwaFilter>};

MIPWARP_SIMD_END
