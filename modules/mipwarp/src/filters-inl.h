// The row driver's filters (WarpRows), one class each in its own file
// (filter_gaussian-inl.h, filter_trilinear-inl.h, filter_ewa-inl.h): what
// they have in common is said here once. Each is constructed from the
// level's Texture and the call's FilterSetup and offers kHandover,
// apply(quad, out) and shadeRun(footprints, y, xs, out) (warp_kernels.cpp).
#include "simd_build.hpp"
#include "work_type.hpp"

#if defined(MIPWARP_FILTERS_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_FILTERS_INL_H
#undef MIPWARP_FILTERS_INL_H
#else
#define MIPWARP_FILTERS_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! The filters for texels T of CN channels, which see the types below as
//! their own.
template <typename T, int CN>
struct Filters {
    using WT = WorkType<T>; //!< the precision of sums and values
    using R = WT;           //!< the geometry's precision
    class GaussianFilter;   //!< FILTER_GAUSSIAN
    class TrilinearFilter;  //!< FILTER_TRILINEAR
    class EwaFilter;        //!< FILTER_EWA
};

template <typename T, int CN>
using GaussianFilter = typename Filters<T, CN>::GaussianFilter;
template <typename T, int CN>
using TrilinearFilter = typename Filters<T, CN>::TrilinearFilter;
template <typename T, int CN>
using EwaFilter = typename Filters<T, CN>::EwaFilter;

MIPWARP_SIMD_END

#endif
