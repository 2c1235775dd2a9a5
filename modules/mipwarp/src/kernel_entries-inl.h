// Each build's entries into its kernels, declared once for the files that
// compile them once per build: each filter's FilterKernels and probes
// (kernels_gaussian.cpp, kernels_ewa.cpp, kernels_trilinear.cpp), the
// pyramid's row of means (kernels_pyramid.cpp), which warp_kernels.cpp's
// dispatch and table of builds join.
#include "kernel_builds.hpp"
#include "simd_build.hpp"

#if defined(MIPWARP_KERNEL_ENTRIES_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_KERNEL_ENTRIES_INL_H
#undef MIPWARP_KERNEL_ENTRIES_INL_H
#else
#define MIPWARP_KERNEL_ENTRIES_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! One filter's kernels in this build (KernelProbes says what the probes do).
struct FilterKernels {
    RunWarp run;
    //! KernelProbes::levelsRead for this filter.
    int (*levelsRead)(const Mipmap& pyramid, const FootprintSource& footprints, Size dsize, const FilterSetup& setup);
    //! KernelProbes::blocksAndRows and KernelProbes::lanes for this filter;
    //! null where it has no block kernel or lanes (FILTER_TRILINEAR).
    void (*blocksAndRows)(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count,
                          float* blocks, float* rows);
    void (*lanes)(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count, float* values,
                  float* plains, uchar* done, float* interpolated);
};

extern const FilterKernels kGaussianKernels;  //!< kernels_gaussian.cpp
extern const FilterKernels kEwaKernels;       //!< kernels_ewa.cpp
extern const FilterKernels kTrilinearKernels; //!< kernels_trilinear.cpp

//! The probes that only one filter has (KernelProbes::coverageRow, KernelProbes::trilinear).
bool probeCoverageRow(const Quad& q, float v, int u0, int stride, int n, const WeightTable& profile, float* fast,
                      float* reference); //!< kernels_gaussian.cpp
void probeTrilinear(const Mipmap& pyramid, const FilterSetup& setup, int borderMode, const Quad* footprints,
                    int count, float* values, float* lambdas); //!< kernels_trilinear.cpp

//! This build's ReduceRow (kernel_builds.hpp), kernels_pyramid.cpp.
void reduceRow(int type, const uchar* top, const uchar* bottom, uchar* out, int n);

MIPWARP_SIMD_END

#endif
