// The entry points, in the shape of cv::warpPerspective: validate every
// argument here (the kernels trust their inputs), resolve dsize, invert M as
// cv2 does unless WARP_INVERSE_MAP, then hand over to the nearest-neighbour
// copy (INTER_NEAREST) or to the footprint filter's driver.
#include "arguments.hpp"
#include "homography_footprints.hpp"
#include "nearest.hpp"
#include "render.hpp"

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

struct WarpCall {
    Matx33d M;       //!< as given, read into 3x3
    bool inverseMap; //!< WARP_INVERSE_MAP: M maps destination to source
    bool affine;     //!< from warpAffine: M's last row is (0, 0, 1)
    Size dsize;
    int interpolation;
    int borderMode; //!< without BORDER_ISOLATED

    //! Destination to source, as cv2 warps with it.
    Matx33d toSource() const { return inverseMap ? M : invertAsOpenCV(M, affine); }
    //! Source to destination. Each inverts M only where asked: a call with
    //! WARP_INVERSE_MAP seldom needs the inverse (cv::invert, 900 instructions).
    Matx33d toDestination() const { return inverseMap ? invertAsOpenCV(M, affine) : M; }
};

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
double frontSign(const WarpCall& call, const Matx33d& toSource, Size srcSize) {
    const auto frontCount = [](const Matx33d& H, Size size) {
        int front = 0;
        for (const Point2d p : {Point2d(-0.5, -0.5), Point2d(size.width - 0.5, -0.5), Point2d(-0.5, size.height - 0.5),
                                Point2d(size.width - 0.5, size.height - 0.5)})
            front += H(2, 0) * p.x + H(2, 1) * p.y + H(2, 2) > 0;
        return front;
    };
    const int destination = frontCount(toSource, call.dsize);
    if (destination == 0) return -1.0;
    const int mode = call.borderMode;
    const bool periodic = mode == BORDER_WRAP || mode == BORDER_REFLECT || mode == BORDER_REFLECT_101;
    if (destination < 4 && !periodic && frontCount(call.toDestination(), srcSize) == 0) return -1.0;
    return 1.0;
}

WarpCall prepare(Size srcSize, InputArray M, int matrixRows, Size dsize, int flags, int borderMode,
                 const WarpParams& params) {
    CV_Check(flags, (flags & ~(INTER_MAX | WARP_FILL_OUTLIERS | WARP_INVERSE_MAP)) == 0,
             "flags may only combine an INTER_* value, WARP_FILL_OUTLIERS and WARP_INVERSE_MAP");
    checkParams(params);
    WarpCall call;
    call.borderMode = borderModeOf(borderMode);
    // As cv::warpPerspective: a size with a side <= 0 (Size::empty) means the source's.
    call.dsize = dsize.empty() ? srcSize : dsize;
    call.interpolation = interpolationOf(flags);
    call.affine = matrixRows == 2;
    call.inverseMap = (flags & WARP_INVERSE_MAP) != 0;
    call.M = readMatrix(M, matrixRows);
    return call;
}

// The part of the call that OpenCV's own warp takes (opencv_interpolation.hpp).
OpenCVInterpolation openCVPart(const WarpCall& call, const Matx33d& toSource, const HomographyFootprints& footprints,
                               Size srcSize, int srcType, const Scalar& borderValue, const WarpParams& params) {
    return OpenCVInterpolation(toSource, call.affine, footprints.areas(), call.dsize, srcSize, srcType,
                               call.interpolation, call.borderMode, borderValue, params.filter);
}

//! The footprints of the call, w > 0 in front of the camera.
HomographyFootprints footprintsOf(const WarpCall& call, const Matx33d& toSource, Size srcSize) {
    return HomographyFootprints(toSource * frontSign(call, toSource, srcSize), srcSize, call.borderMode);
}

// INTER_NEAREST copies the pixels cv2 picks; the other flags filter the
// footprints on the pyramid (built here from an image, only for them),
// where OpenCV's own warp has not already interpolated every pixel.
// `matrixRows` is 3 for warpPerspective and 2 for warpAffine.
template <class Source>
void warp(const Source& src, OutputArray dst, InputArray M, int matrixRows, Size dsize, int flags, int borderMode,
          const Scalar& borderValue, const WarpParams& params) {
    const WarpCall call = prepare(levelZero(src).size(), M, matrixRows, dsize, flags, borderMode, params);
    const Matx33d toSource = call.toSource();
    if (call.interpolation == INTER_NEAREST) {
        const Mat& image = levelZero(src);
        const auto points = call.affine ? affinePoints(toSource, image.type())
                                        : perspectivePoints(toSource, image.type(), call.dsize);
        return renderNearest(image, *points, dst, call.dsize, call.borderMode, borderValue);
    }
    const Mat& image = levelZero(src);
    const HomographyFootprints footprints = footprintsOf(call, toSource, image.size());
    const OpenCVInterpolation byOpenCV = openCVPart(call, toSource, footprints, image.size(), image.type(), borderValue,
                                                    params);
    if (byOpenCV.whole()) return renderByOpenCV(image, byOpenCV, dst, call.dsize, call.borderMode);
    renderWarp(pyramidOf(src), footprints, dst, call.dsize, call.interpolation, call.borderMode, borderValue, params,
               byOpenCV.region().empty() ? nullptr : &byOpenCV);
}

} // namespace

bool returnsOpenCVWarp(Size srcSize, int srcType, InputArray M, Size dsize, int flags, int borderMode,
                       const WarpParams& params, bool affine) {
    const WarpCall call = prepare(srcSize, M, affine ? 2 : 3, dsize, flags, borderMode, params);
    if (call.interpolation == INTER_NEAREST) return true;
    const Matx33d toSource = call.toSource();
    const HomographyFootprints footprints = footprintsOf(call, toSource, srcSize);
    return openCVPart(call, toSource, footprints, srcSize, srcType, Scalar(), params).whole();
}

void warpPerspective(InputArray src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                     const Scalar& borderValue, const WarpParams& params) {
    warp(checkedSource(src, flags), dst, M, 3, dsize, flags, borderMode, borderValue, params);
}

void warpAffine(InputArray src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                const Scalar& borderValue, const WarpParams& params) {
    warp(checkedSource(src, flags), dst, M, 2, dsize, flags, borderMode, borderValue, params);
}

void warpPerspective(const Mipmap& src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                     const Scalar& borderValue, const WarpParams& params) {
    warp(src, dst, M, 3, dsize, flags, borderMode, borderValue, params);
}

void warpAffine(const Mipmap& src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                const Scalar& borderValue, const WarpParams& params) {
    warp(src, dst, M, 2, dsize, flags, borderMode, borderValue, params);
}

} // namespace mipwarp
} // namespace cv
