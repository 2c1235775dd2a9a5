// The footprint filter's entry below warp.cpp and remap.cpp: a FootprintSource
// rendered into the destination by the kernels' build (kernel_builds.hpp).
#ifndef MIPWARP_RENDER_HPP
#define MIPWARP_RENDER_HPP

#include "footprint_source.hpp"

namespace cv {
namespace mipwarp {

//! The source of a call, a pyramid or an image: its image, and its pyramid
//! (built only where a filter needs one).
inline const Mat& levelZero(const Mipmap& src) { return src.level(0); }
inline const Mat& levelZero(const Mat& src) { return src; }
inline const Mipmap& pyramidOf(const Mipmap& src) { return src; }
inline Mipmap pyramidOf(const Mat& src) { return Mipmap(src); }

//! Creates `dst` of size `dsize` and the pyramid's type and fills it from
//! `pyramid` through `footprints`. A `dst` that shares memory with the source
//! (level 0) is rendered aside and copied, so dst may be src itself.
//! `plan`, where given, has OpenCV's warp fill its region first (or, where
//! `regionFilled`, finds it filled by the caller's), which the filter then
//! leaves where magnified and blends into in the hand-over band.
void renderWarp(const Mipmap& pyramid, const FootprintSource& footprints, OutputArray dst, Size dsize,
                int interpolation, int borderMode, const Scalar& borderValue, const WarpParams& params,
                const WarpPlan* plan = nullptr, bool regionFilled = false);

//! The whole call by OpenCV's warp (WarpPlan::PATH_OPENCV), with renderWarp's
//! rules for the destination.
void renderByOpenCV(const Mat& src, const WarpPlan& plan, OutputArray dst, const Scalar& borderValue);

} // namespace mipwarp
} // namespace cv

#endif
