// The entry points, in the shape of cv::warpPerspective: validate every
// argument here (the kernels trust their inputs), resolve dsize, invert M
// unless WARP_INVERSE_MAP, then hand over to the driver.
#include "arguments.hpp"
#include "homography_footprints.hpp"
#include "warp_driver.hpp"

namespace cv {
namespace mipwarp {
namespace {

struct WarpCall {
    Matx33d toSource; //!< destination to source, w > 0 in front of the camera
    Size dsize;
    int interpolation;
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
double frontSign(const Matx33d& toSource, const Matx33d& toDestination, Size srcSize, Size dsize, int borderMode) {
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
    if (destination < 4 && !periodic && frontCount(toDestination, srcSize) == 0) return -1.0;
    return 1.0;
}

WarpCall prepare(Size srcSize, InputArray M, int matrixRows, Size dsize, int flags, int borderMode,
                 const WarpParams& params) {
    CV_Check(flags, (flags & ~(INTER_MAX | WARP_FILL_OUTLIERS | WARP_INVERSE_MAP)) == 0,
             "flags may only combine an INTER_* value, WARP_FILL_OUTLIERS and WARP_INVERSE_MAP");
    checkBorder(borderMode);
    checkParams(params);
    // Not dsize.area(), which overflows int above 2^31 pixels.
    if (dsize.width < 0 || dsize.height < 0 || ((dsize.width == 0) != (dsize.height == 0)))
        CV_Error(Error::StsBadSize, format("dsize must be positive, or (0, 0) for the size of src; got %dx%d",
                                           dsize.width, dsize.height));
    WarpCall call;
    call.dsize = dsize == Size() ? srcSize : dsize;
    call.interpolation = interpolationOf(flags);

    const Matx33d m = readMatrix(M, matrixRows);
    Matx33d unused, inverse;
    const double conditioning = invert(m, unused, DECOMP_SVD); // smallest / largest singular value
    if (!(conditioning > 1e-13)) CV_Error(Error::StsBadArg, "M is singular (or nearly so): it has no inverse");
    invert(m, inverse, DECOMP_LU); // exact for translations and scales by powers of two
    call.toSource = (flags & WARP_INVERSE_MAP) ? m : inverse;
    const Matx33d toDestination = (flags & WARP_INVERSE_MAP) ? inverse : m;

    call.toSource *= frontSign(call.toSource, toDestination, srcSize, call.dsize, borderMode);
    return call;
}

void warp(const Mipmap& src, OutputArray dst, const WarpCall& call, int borderMode, const Scalar& borderValue,
          const WarpParams& params) {
    const HomographyFootprints footprints(call.toSource, src.size(), borderMode);
    renderWarp(src, footprints, dst, call.dsize, call.interpolation, borderMode, borderValue, params);
}

} // namespace

void warpPerspective(const Mipmap& src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                     const Scalar& borderValue, const WarpParams& params) {
    const WarpCall call = prepare(src.size(), M, 3, dsize, flags, borderMode, params);
    warp(src, dst, call, borderMode, borderValue, params);
}

void warpPerspective(InputArray src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                     const Scalar& borderValue, const WarpParams& params) {
    checkSource(src);
    const WarpCall call = prepare(src.size(), M, 3, dsize, flags, borderMode, params);
    warp(Mipmap(src), dst, call, borderMode, borderValue, params);
}

void warpAffine(const Mipmap& src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                const Scalar& borderValue, const WarpParams& params) {
    const WarpCall call = prepare(src.size(), M, 2, dsize, flags, borderMode, params);
    warp(src, dst, call, borderMode, borderValue, params);
}

void warpAffine(InputArray src, OutputArray dst, InputArray M, Size dsize, int flags, int borderMode,
                const Scalar& borderValue, const WarpParams& params) {
    checkSource(src);
    const WarpCall call = prepare(src.size(), M, 2, dsize, flags, borderMode, params);
    warp(Mipmap(src), dst, call, borderMode, borderValue, params);
}

} // namespace mipwarp
} // namespace cv
