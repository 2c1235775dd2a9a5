// Where no footprint is filtered the warp's result is cv2's interpolation, so
// there the warp is OpenCV's own (the same code, the same cost): the pixels a
// WarpPlan gives OpenCV (the whole call, or the rectangle of the magnified
// pixels and the hand-over band, which the footprint filter then leaves or
// blends into: FilterSetup::interpolated), warped by the OpenCV linked here.
#ifndef MIPWARP_OPENCV_INTERPOLATION_HPP
#define MIPWARP_OPENCV_INTERPOLATION_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

//! OpenCV's warp of `src` (level 0) into the plan's openCVRegion() of `dst`,
//! `borderValue` under BORDER_CONSTANT.
void warpRegionByOpenCV(const Mat& src, Mat& dst, const WarpPlan& plan, const Scalar& borderValue);

} // namespace mipwarp
} // namespace cv

#endif
