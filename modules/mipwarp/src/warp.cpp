// The entry points, in the shape of cv::warpPerspective: the call's plan
// (warp_plan.cpp: every argument validated there, the kernels trust their
// inputs, dsize resolved, M inverted as cv2 does unless WARP_INVERSE_MAP),
// then the path it chose: the nearest-neighbour copy (INTER_NEAREST),
// OpenCV's own warp of the whole call, or the footprint filter's driver after
// OpenCV's warp of the plan's region.
#include "arguments.hpp"
#include "homography_footprints.hpp"
#include "linear_light.hpp"
#include "nearest.hpp"
#include "render.hpp"

namespace cv {
namespace mipwarp {
namespace {

// INTER_NEAREST copies the pixels cv2 picks; the other flags filter the
// footprints on the pyramid (built here from an image, only for them),
// where OpenCV's own warp has not already interpolated every pixel. In
// linear light the whole plan runs on the decoded image (a pyramid's level
// 0, its linear pyramid built for the call); INTER_NEAREST copies codes,
// which the exact round trip would give back alike.
template <class Source>
void run(const Source& src, OutputArray dst, const WarpPlan& plan, const Scalar& borderValue, bool regionFilled) {
    const Mat& image = levelZero(src);
    CV_Assert(image.size() == plan.srcSize() && image.type() == plan.srcType() && "src is not the plan's source");
    if (plan.params().linearLight && plan.path() != WarpPlan::PATH_NEAREST) {
        CV_Assert(!regionFilled && "a plan in linear light warps OpenCV's region itself: a caller with its own "
                                   "OpenCV decodes (toLinearLight) and plans the linear image without linearLight");
        return warpInLinearLight(image, dst, plan.dsize(), plan.borderMode(), borderValue,
                                 [&](const Mat& linear, Mat& linearDst, const Scalar& linearBorderValue) {
                                     run(linear, linearDst, plan.inLinearLight(), linearBorderValue, false);
                                 });
    }
    switch (plan.path()) {
    case WarpPlan::PATH_NEAREST: {
        const Matx33d& toSource = plan.toSource();
        const auto points = plan.affine() ? affinePoints(toSource, image.type())
                                          : perspectivePoints(toSource, image.type(), plan.dsize());
        return renderNearest(image, *points, dst, plan.dsize(), plan.borderMode(), borderValue);
    }
    case WarpPlan::PATH_OPENCV: return renderByOpenCV(image, plan, dst, borderValue);
    case WarpPlan::PATH_PREFILTER: {
        Mat blurred;
        prefilterSource(src, blurred, plan, borderValue);
        return renderByOpenCV(blurred, plan, dst, borderValue);
    }
    case WarpPlan::PATH_FILTER: break;
    }
    const HomographyFootprints footprints(plan.footprintMap(), image.size(), plan.borderMode());
    renderWarp(pyramidOf(src), footprints, dst, plan.dsize(), plan.interpolation(), plan.borderMode(), borderValue,
               plan.params(), plan.openCVRegion().empty() ? nullptr : &plan, regionFilled);
}

//! The plan of a warp of `src` (checked for `flags`), `affine` from warpAffine.
template <class Source>
WarpPlan planOf(const Source& src, InputArray M, Size dsize, int flags, int borderMode, const WarpParams& params,
                bool affine) {
    const Mat& image = levelZero(src);
    return WarpPlan(image.size(), image.type(), M, dsize, flags, borderMode, params, affine);
}

} // namespace

void warpPlanned(InputArray src, OutputArray dst, const WarpPlan& plan, const Scalar& borderValue, bool regionFilled) {
    run(checkedSource(src, plan.interpolation()), dst, plan, borderValue, regionFilled);
}

void warpPlanned(const Mipmap& src, OutputArray dst, const WarpPlan& plan, const Scalar& borderValue,
                 bool regionFilled) {
    run(src, dst, plan, borderValue, regionFilled);
}

void warpPerspective(InputArray src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                     const Scalar& borderValue, const WarpParams& params) {
    const Mat image = checkedSource(src, flags);
    run(image, dst, planOf(image, M, dsize, flags, borderMode, params, false), borderValue, false);
}

void warpAffine(InputArray src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                const Scalar& borderValue, const WarpParams& params) {
    const Mat image = checkedSource(src, flags);
    run(image, dst, planOf(image, M, dsize, flags, borderMode, params, true), borderValue, false);
}

void warpPerspective(const Mipmap& src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                     const Scalar& borderValue, const WarpParams& params) {
    run(src, dst, planOf(src, M, dsize, flags, borderMode, params, false), borderValue, false);
}

void warpAffine(const Mipmap& src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                const Scalar& borderValue, const WarpParams& params) {
    run(src, dst, planOf(src, M, dsize, flags, borderMode, params, true), borderValue, false);
}

} // namespace mipwarp
} // namespace cv
