// The plan of a warp, decided once per call (mipwarp.hpp's WarpPlan): the
// arguments read as cv::warpPerspective reads them, M inverted as it inverts
// it, then which pixels are OpenCV's own warp, as OpenCV's warp tries its
// accelerated paths as guarded early returns before its one invoker. Nothing
// after this decides it again: the C++ entry points and the Python extension
// run the same plan.
#include "arguments.hpp"
#include "footprint_areas.hpp"
#include "pyramid_shape.hpp"

#include <glm/gtc/type_ptr.hpp>

namespace cv {
namespace mipwarp {
namespace {

// M inverted as cv::warpPerspective (cv::invert with DECOMP_LU) and
// cv::warpAffine (its 2x2 inverse) invert it, to the bit. An exactly singular
// M gives the zero matrix there: under a homography every pixel then lies at
// infinity, under an affine map at the source's origin, as in cv2.
Matx33d invertAsOpenCV(const Matx33d& m, bool affine) {
    if (!affine) {
        Matx33d inverse;
        invert(m, inverse, DECOMP_LU);
        return inverse;
    }
    double D = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
    D = D != 0 ? 1. / D : 0;
    const double a11 = m(1, 1) * D, a22 = m(0, 0) * D, a12 = m(0, 1) * -D, a21 = m(1, 0) * -D;
    const double b1 = -a11 * m(0, 2) - a12 * m(1, 2), b2 = -a21 * m(0, 2) - a22 * m(1, 2);
    return Matx33d(a11, a12, b1, a21, a22, b2, 0, 0, 1);
}

// M as a 3x3 double matrix; `rows` is 3 for a homography and 2 for an affine map.
Matx33d readMatrix(InputArray M, int rows) {
    CV_Assert(!M.empty() && "M is empty");
    CV_CheckType(M.type(), M.type() == CV_32FC1 || M.type() == CV_64FC1, "M must be CV_32F or CV_64F");
    const Mat m = M.getMat();
    if (m.rows != rows || m.cols != 3)
        CV_Error(Error::StsBadSize, format("M must be %dx3, got %dx%d", rows, m.rows, m.cols));
    Matx33d out = Matx33d::eye();
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < 3; ++c) out(r, c) = m.depth() == CV_32F ? m.at<float>(r, c) : m.at<double>(r, c);
    for (int i = 0; i < 9; ++i)
        if (!std::isfinite(out.val[i])) CV_Error(Error::StsBadArg, "M must hold finite numbers (no NaN or Inf)");
    return out;
}

// A homography and its negation map alike, but only one sign of w marks the
// points in front of the camera. The sign of M itself decides, as for a camera
// matrix K [r1 r2 t] whose depth is positive in front, except where that would
// hide what the caller evidently wants to see: where the line at infinity
// misses the destination every pixel is in front, and where it crosses the
// destination without a periodic border, the side that holds the whole source
// (when the source lies on one side of the camera) is the front.
// `toDestination` is computed only where needed (cv::invert, 900 instructions).
template <class ToDestination>
double frontSign(const Matx33d& toSource, ToDestination&& toDestination, Size dsize, Size srcSize, int borderMode) {
    const auto frontCount = [](const Matx33d& H, Size size) {
        int front = 0;
        for (const Point2d p : {Point2d(-0.5, -0.5), Point2d(size.width - 0.5, -0.5), Point2d(-0.5, size.height - 0.5),
                                Point2d(size.width - 0.5, size.height - 0.5)})
            front += H(2, 0) * p.x + H(2, 1) * p.y + H(2, 2) > 0;
        return front;
    };
    const int destination = frontCount(toSource, dsize);
    if (destination == 0) return -1.0;
    const bool periodic = borderMode == BORDER_WRAP || borderMode == BORDER_REFLECT || borderMode == BORDER_REFLECT_101;
    if (destination < 4 && !periodic && frontCount(toDestination(), srcSize) == 0) return -1.0;
    return 1.0;
}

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

//! FILTER_PREFILTER's Gaussian: variance a (m^2 - 1)^p per axis in texels of
//! the level read, m the footprint's extent along the axis there. Fitted on
//! bench/augmentation's set against the box reference (fit_prefilter.py): the
//! recipe of scikit-image and kornia, a = 1/4, p = 1, blurs the mild shrinks
//! too little and the 2x ones too much (+0 to +9 dB over INTER_LINEAR);
//! a = 0.3, p = 0.35 gains +3.7 to +12.9 dB on every case but the 0.98
//! rotation (+0.8), whose footprint is 1.02 texels.
constexpr double kPrefilterScale = 0.3, kPrefilterPower = 0.35;
//! The widest Gaussian, in texels of the level read: the level follows the
//! shorter extent, so only a footprint more than about 10^6 times longer than
//! wide reaches it (there it blurs that axis too little), and the kernel's
//! reach (3 sigma) and the extended copy stay bounded for any M.
constexpr double kWidestPrefilter = 32.0;

} // namespace

void WarpPlan::planPrefilter() {
    path_ = PATH_PREFILTER;
    region_ = Rect(Point(), dsize_);
    // The footprint at the destination's centre: the Jacobian of the map
    // there (w > 0 in front), its squared extents along the source's axes in
    // texels, vx = J00^2 + J01^2 and vy likewise (the pixel's box has x
    // variance vx / 12, a texel 1 / 12).
    const Matx33d& F = footprintMap_;
    const Vec3d h = F * Vec3d((dsize_.width - 1) * 0.5, (dsize_.height - 1) * 0.5, 1.0);
    if (!(h[2] > 0)) return;
    double extent[2];
    for (int i = 0; i < 2; ++i) {
        const double a = (F(i, 0) - h[i] / h[2] * F(2, 0)) / h[2], b = (F(i, 1) - h[i] / h[2] * F(2, 1)) / h[2];
        extent[i] = a * a + b * b;
    }
    // Level 0 below a 4x shrink, else the level whose texels the shorter
    // extent spans 2 to 4 times (the pyramid's 2x2 means blur part of the
    // way; a coarser level's own edges, extended by the warp's border, cost
    // quality: measured), then the Gaussian.
    const double shorter = std::sqrt(std::min(extent[0], extent[1]));
    if (!(shorter < 1e300)) return;
    prefilterLevel_ = shorter >= 4 ? std::min((int)std::floor(std::log2(shorter / 2)), pyramidLevels(srcSize_) - 1) : 0;
    const double perLevel = std::ldexp(1.0, -2 * prefilterLevel_);
    for (int i = 0; i < 2; ++i)
        prefilterSigma_[i] = std::min(
            kWidestPrefilter,
            std::sqrt(kPrefilterScale * std::pow(std::max(0.0, extent[i] * perLevel - 1.0), kPrefilterPower)));
}

WarpPlan::WarpPlan(Size srcSize, int srcType, InputArray M, Size dsize, int flags, int borderMode,
                   const WarpParams& params, bool affine)
    : srcSize_(srcSize), srcType_(srcType), affine_(affine), params_(params) {
    CV_Check(flags, (flags & ~(INTER_MAX | WARP_FILL_OUTLIERS | WARP_INVERSE_MAP)) == 0,
             "flags may only combine an INTER_* value, WARP_FILL_OUTLIERS and WARP_INVERSE_MAP");
    checkParams(params);
    checkLinearLight(params, srcType);
    borderMode_ = borderModeOf(borderMode);
    // As cv::warpPerspective: a size with a side <= 0 (Size::empty) means the source's.
    dsize_ = dsize.empty() ? srcSize : dsize;
    interpolation_ = interpolationOf(flags);
    const Matx33d given = readMatrix(M, affine ? 2 : 3);
    const bool inverseMap = (flags & WARP_INVERSE_MAP) != 0;
    toSource_ = inverseMap ? given : invertAsOpenCV(given, affine);
    footprintMap_ = toSource_;
    path_ = PATH_NEAREST;
    if (interpolation_ == INTER_NEAREST) return;
    const auto toDestination = [&] { return inverseMap ? invertAsOpenCV(given, affine) : given; };
    footprintMap_ = toSource_ * frontSign(toSource_, toDestination, dsize_, srcSize, borderMode_);

    // The guarded early returns: where OpenCV's warp computes what mipwarp
    // promises, and reaches every point, the whole call is OpenCV's where
    // every footprint holds at most a texel.
    path_ = PATH_FILTER;
    const Rect all(Point(), dsize_);
    // FILTER_PREFILTER is OpenCV's warp of a blurred level wherever OpenCV
    // warps the call (else the default filter's path).
    if (params.filter == FILTER_PREFILTER) {
        if (openCVReaches(toSource_, dsize_, srcSize, borderMode_) &&
            (CV_MAT_CN(srcType) <= 4 || interpolation_ == INTER_LINEAR))
            planPrefilter();
        return;
    }
    if (!openCVMatches(srcType, interpolation_, borderMode_) || !openCVReaches(toSource_, dsize_, srcSize, borderMode_))
        return;
    if (params.filter == FILTER_TRILINEAR) {
        if (affine && trilinearMagnifies(toSource_)) path_ = PATH_OPENCV, region_ = all;
        return;
    }
    const FootprintAreas areas(glm::transpose(glm::make_mat3(footprintMap_.val)));
    if (areas.allAtMostOneTexel(all)) {
        path_ = PATH_OPENCV, region_ = all;
        return;
    }
    // Part of the destination: the filter renders groups of channels apart.
    if (CV_MAT_CN(srcType) > 4) return;
    // The pixels whose values OpenCV's interpolation makes or takes part in:
    // the magnified ones, which the filter leaves as they are, and the
    // hand-over band's, whose blend takes OpenCV's interpolation as the
    // filter's partner under every flag (WarpRows::shade), so that the band
    // continues the magnified pixels beside it without a seam; OpenCV's
    // vector code interpolates them at a fraction of the cost of one pixel at
    // a time. Their rows' runs, bounded by a rectangle (which may be all of
    // the destination): the filter still shades the pixels in it whose
    // footprints hold more than a texel.
    const double texels = (double)kHandoverEnd * kHandoverEnd;
    Rect region;
    for (int y = 0; y < dsize_.height; ++y) {
        const Range run = areas.mayHoldAtMost(y, Range(0, dsize_.width), texels);
        if (!run.empty()) region |= Rect(run.start, y, run.size(), 1);
    }
    if (!region.empty() && areas.inFront(region)) region_ = region;
}

Matx33d WarpPlan::openCVMatrix() const {
    // Level k's point of level-0 point u is (u + 1/2) 2^-k - 1/2.
    const double s = std::ldexp(1.0, -prefilterLevel_), t = 0.5 * s - 0.5;
    const Matx33d toLevel = prefilterLevel_ == 0 ? toSource_ : Matx33d(s, 0, t, 0, s, t, 0, 0, 1) * toSource_;
    // The region's own origin: its point (x, y) is (x + x0, y + y0) of the call's.
    if (region_.tl() == Point()) return toLevel;
    return toLevel * Matx33d(1, 0, region_.x, 0, 1, region_.y, 0, 0, 1);
}

namespace {

//! prefilterSource of the plan's level.
void blurLevel(const Mat& level, OutputArray blurred, const WarpPlan& plan, const Scalar& borderValue) {
    const Vec2d sigma = plan.prefilterSigma();
    if (sigma[0] == 0 && sigma[1] == 0) return level.copyTo(blurred);
    // The level extended by the kernel's reach under the call's border, and
    // blurred on its own part, the filter reading the extension beside it.
    const int rx = (int)std::ceil(3 * sigma[0]), ry = (int)std::ceil(3 * sigma[1]);
    const int mode = plan.borderMode() == BORDER_TRANSPARENT ? BORDER_REPLICATE : plan.borderMode();
    Mat extended;
    copyMakeBorder(level, extended, ry, ry, rx, rx, mode, borderValue);
    GaussianBlur(extended(Rect(rx, ry, level.cols, level.rows)), blurred, Size(2 * rx + 1, 2 * ry + 1), sigma[0],
                 sigma[1], BORDER_REPLICATE);
}

} // namespace

void prefilterSource(InputArray src, OutputArray blurred, const WarpPlan& plan, const Scalar& borderValue) {
    const Mat image = src.getMat();
    CV_Assert(plan.path() == WarpPlan::PATH_PREFILTER && image.size() == plan.srcSize() &&
              image.type() == plan.srcType() && "src is not the source of a PATH_PREFILTER plan");
    if (plan.prefilterLevel() == 0) return blurLevel(image, blurred, plan, borderValue);
    prefilterSource(Mipmap(image), blurred, plan, borderValue);
}

void prefilterSource(const Mipmap& src, OutputArray blurred, const WarpPlan& plan, const Scalar& borderValue) {
    CV_Assert(plan.path() == WarpPlan::PATH_PREFILTER && src.level(0).size() == plan.srcSize() &&
              src.type() == plan.srcType() && "src is not the source of a PATH_PREFILTER plan");
    blurLevel(src.level(plan.prefilterLevel()), blurred, plan, borderValue);
}

} // namespace mipwarp
} // namespace cv
