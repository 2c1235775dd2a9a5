#include "opencv_interpolation.hpp"

#include <opencv2/imgproc.hpp>

namespace cv {
namespace mipwarp {
namespace {

//! cv::remap keeps a point's integer part in a short (INTER_BITS = 5 of the
//! fixed-point int are the fraction): points within this many texels of the
//! origin are exact, those beyond saturate.
constexpr double kShortReach = 32767.0 - 16.0;

//! Whether OpenCV's warp computes what mipwarp promises for a magnified pixel
//! of this type, flag and border: OpenCV 4.6's float kernels move a constant
//! image by an ulp (their weights do not sum to 1 exactly), which mipwarp
//! keeps constant, and CV_64F keeps its double coordinates; OpenCV refuses
//! cubic and Lanczos beyond 4 channels; under BORDER_TRANSPARENT OpenCV 4.6
//! writes pixels that cv2 5.1 (and mipwarp) leave (docs/cv2_parity.md).
bool openCVMatches(int type, int interpolation, int borderMode) {
    const int depth = CV_MAT_DEPTH(type), cn = CV_MAT_CN(type);
    if (cn > 4 && interpolation != INTER_LINEAR) return false;
    return (depth == CV_8U || depth == CV_16U || depth == CV_16S) && borderMode != BORDER_TRANSPARENT;
}

//! Whether cv::remap's short coordinates reach every point the warp reads:
//! under a periodic border each point of the destination's image in the
//! source (the convex quad of its corners', w > 0 there), under the others
//! the source itself (a saturated point beyond it extends the border alike).
bool openCVReaches(const Matx33d& toSource, Size dsize, Size srcSize, int borderMode) {
    if (borderMode != BORDER_WRAP && borderMode != BORDER_REFLECT && borderMode != BORDER_REFLECT_101)
        return srcSize.width < kShortReach && srcSize.height < kShortReach;
    for (const double X : {-0.5, dsize.width - 0.5})
        for (const double Y : {-0.5, dsize.height - 0.5}) {
            const Vec3d h = toSource * Vec3d(X, Y, 1.0);
            if (!(std::abs(h[0]) < kShortReach * std::abs(h[2]) && std::abs(h[1]) < kShortReach * std::abs(h[2])))
                return false;
        }
    return true;
}

//! FILTER_TRILINEAR's magnification (lambda <= 0, its Jacobian's columns at
//! most a texel long) for an affine map, the same for every pixel.
bool trilinearMagnifies(const Matx33d& A) {
    constexpr double kOne = FootprintAreas::kOneTexel;
    return std::hypot(A(0, 0), A(1, 0)) <= kOne && std::hypot(A(0, 1), A(1, 1)) <= kOne;
}

//! The caller's OpenCV warp (setOpenCVWarp), or null for the linked OpenCV's,
//! and whether it rounds INTER_LINEAR's coordinates to 1/32 texel.
OpenCVWarpFunction callersWarp = nullptr;
bool callersGrid = false;

} // namespace

void setOpenCVWarp(OpenCVWarpFunction warp, bool fixedPointGrid) {
    callersWarp = warp;
    callersGrid = warp && fixedPointGrid;
}

bool openCVsLinearOnFixedPointGrid() { return callersWarp ? callersGrid : CV_VERSION_MAJOR < 5; }

OpenCVInterpolation::OpenCVInterpolation(const Matx33d& toSource, bool affine, const FootprintAreas& areas,
                                         Size dsize, Size srcSize, int type, int interpolation, int borderMode,
                                         const Scalar& borderValue, int filter)
    : toSource_(toSource), affine_(affine), dsize_(dsize), interpolation_(interpolation), borderMode_(borderMode),
      borderValue_(borderValue), part_(partOf(areas, type, interpolation, filter, srcSize)) {}

OpenCVInterpolation::Part OpenCVInterpolation::partOf(const FootprintAreas& areas, int type, int interpolation,
                                                      int filter, Size srcSize) const {
    const Rect all(Point(), dsize_);
    const Part none{Rect(), false}, whole{all, true};
    if (!openCVMatches(type, interpolation, borderMode_) || !openCVReaches(toSource_, dsize_, srcSize, borderMode_))
        return none;
    if (filter == FILTER_TRILINEAR) return affine_ && trilinearMagnifies(toSource_) ? whole : none;
    if (areas.allAtMostOneTexel(all)) return whole;
    // Part of the destination: the filter renders groups of channels apart.
    if (CV_MAT_CN(type) > 4) return none;
    // The pixels whose values OpenCV's interpolation makes or takes part in:
    // the magnified ones, which the filter leaves as they are (an affine map
    // has none unless all are), and under INTER_CUBIC and INTER_LANCZOS4 the
    // hand-over band's, whose blend takes it as the partner of the filter
    // (WarpRows::shade): OpenCV's vector code interpolates them at a
    // fraction of the cost of one pixel at a time.
    const bool band = interpolation != INTER_LINEAR;
    if (affine_ && !band) return none;
    const double texels = band ? (double)kHandoverEnd * kHandoverEnd : 1.0;
    // The rows' runs of those pixels, bounded by a rectangle (which may be
    // all of the destination): the filter still shades the pixels in it
    // whose footprints hold more than a texel.
    Rect region;
    for (int y = 0; y < dsize_.height; ++y) {
        const Range run = areas.mayHoldAtMost(y, Range(0, dsize_.width), texels);
        if (!run.empty()) region |= Rect(run.start, y, run.size(), 1);
    }
    return !region.empty() && areas.inFront(region) ? Part{region, false} : none;
}

void OpenCVInterpolation::render(const Mat& src, Mat& dst) const {
    const Rect& region = part_.region;
    if (region.empty()) return;
    // The region's own origin: destination point (x, y) of the region is
    // (x + x0, y + y0) of the call's.
    const Matx33d shifted = toSource_ * Matx33d(1, 0, region.x, 0, 1, region.y, 0, 0, 1);
    const Matx33d& M = region.tl() == Point() ? toSource_ : shifted;
    Mat target = dst(region);
    const int flags = interpolation_ | WARP_INVERSE_MAP;
    if (callersWarp && callersWarp(src, target, M, affine_, flags, borderMode_, borderValue_)) return;
    if (affine_) cv::warpAffine(src, target, Mat(M).rowRange(0, 2), region.size(), flags, borderMode_, borderValue_);
    else cv::warpPerspective(src, target, Mat(M), region.size(), flags, borderMode_, borderValue_);
}

} // namespace mipwarp
} // namespace cv
