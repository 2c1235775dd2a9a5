// The row driver's filters (WarpRows), one class each in its own file
// (filter_gaussian-inl.h, filter_trilinear-inl.h, filter_ewa-inl.h): what
// they have in common is said here once. Each is constructed from the
// level's Texture and the call's FilterSetup and offers kHandover,
// apply(quad, out) and the hooks of FilterHooks (the row driver, warp_rows-inl.h).
#include "footprint_source.hpp"
#include "simd_build.hpp"
#include "work_type.hpp"

#include <algorithm>

#if defined(MIPWARP_FILTERS_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_FILTERS_INL_H
#undef MIPWARP_FILTERS_INL_H
#else
#define MIPWARP_FILTERS_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! The row driver's hooks into a filter, which a filter overrides where it
//! does better than apply() one pixel at a time.
template <typename T, int CN>
struct FilterHooks {
    //! The run of xs on row y that the filter shaded itself into `out` (a
    //! row kernel from the matrix alone); by default none.
    Range shadeRun(const FootprintSource&, int, Range xs, T*) const { return Range(xs.start, xs.start); }
    //! The footprints quads[0, n) of a row, with their statuses, taken
    //! together where the filter can: done[x] says what it computed of
    //! footprint x, LANE_FILTERED its filtered value into values[x CN + c]
    //! (with LANE_FINAL: the pixel's value, the hand-over done), and
    //! LANE_INTERPOLATED the hand-over's interpolation into plains[x CN + c]
    //! (pixel_lanes-inl.h); by default nothing. On entry done[x] is
    //! LANE_INTERPOLATED where the driver gave plains[x CN + c] (OpenCV's
    //! value, the partner in the WarpPlan's region), else 0.
    void filterRun(const Quad_<WorkType<T>>*, const uchar*, int n, WorkType<T>*, WorkType<T>*, uchar* done) const {
        std::fill(done, done + n, uchar(0));
    }
    //! Whether the filter takes a row's projective run (ProjectiveRun) from
    //! its matrix alone, in filterMatrixRun; by default not.
    bool takesMatrix() const { return false; }
    //! filterRun() of the pixels xs of row y in its projective run, their
    //! footprints computed from `toSource` (all FOOTPRINT_FILTER): the arrays
    //! are the row's, indexed by x, and quads[x] and status[x] are written for
    //! every pixel the driver still shades. Called only where takesMatrix().
    void filterMatrixRun(const glm::dmat3&, int, Range, Quad_<WorkType<T>>*, uchar*, WorkType<T>*, WorkType<T>*,
                         uchar*) const {
        CV_Error(Error::StsInternal, "filterMatrixRun of a filter that takes no matrix");
    }
};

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
