// The remap entry points, in the shape of cv::remap: validate the maps, then
// hand over to the nearest-neighbour copy (INTER_NEAREST, on the maps as
// they are) or to the footprint filter's driver, whose footprints are read
// off one CV_32FC2 map of source points (as cv::convertMaps makes it).
#include "arguments.hpp"
#include "linear_light.hpp"
#include "nearest.hpp"
#include "remap_footprints.hpp"
#include "render.hpp"

namespace cv {
namespace mipwarp {
namespace {

// Throws unless the maps are one of cv::remap's formats: two CV_32FC1 planes,
// CV_32FC2 points, or the fixed-point pair of cv::convertMaps (integer points
// in CV_16SC2 and the subpixel index y * INTER_TAB_SIZE + x, in 1/32 of a
// pixel, in CV_16UC1, or no index for integer maps).
void checkMaps(InputArray map1, InputArray map2) {
    CV_Assert(!map1.empty() && "map1 is empty");
    CV_Assert(map1.dims() <= 2 && map2.dims() <= 2 && "the maps must be 2-dimensional");
    if (!map2.empty() && map2.size() != map1.size())
        CV_Error(Error::StsUnmatchedSizes, format("map2 (%dx%d) must have the size of map1 (%dx%d)", map2.cols(),
                                                  map2.rows(), map1.cols(), map1.rows()));
    const int t1 = map1.type(), t2 = map2.empty() ? -1 : map2.type();
    if ((t1 == CV_32FC2 && t2 == -1) || (t1 == CV_32FC1 && t2 == CV_32FC1) ||
        (t1 == CV_16SC2 && (t2 == CV_16UC1 || t2 == -1)))
        return;
    CV_Error(Error::StsUnsupportedFormat,
             format("unsupported maps %s and %s: use CV_32FC1 with CV_32FC1, CV_32FC2 with an empty map2, or "
                    "CV_16SC2 with CV_16UC1 or an empty map2 (the fixed-point maps of cv::convertMaps)",
                    typeToString(t1).c_str(), t2 < 0 ? "empty" : typeToString(t2).c_str()));
}

// The source point of every destination pixel as one CV_32FC2 map, used in
// place where it is one already.
Mat pointMap(const Mat& map1, const Mat& map2) {
    if (map1.type() == CV_32FC2) return map1;
    Mat points;
    // convertMaps takes a CV_16SC2 map alone only when told it is for INTER_NEAREST.
    convertMaps(map1, map2, points, noArray(), CV_32FC2, map2.empty());
    return points;
}

struct RemapCall {
    Mat map1, map2;
    int interpolation;
    int borderMode; //!< without BORDER_ISOLATED
};

RemapCall prepare(OutputArray dst, InputArray map1, InputArray map2, int interpolation, int borderMode,
                  const WarpParams& params) {
    CV_Check(interpolation, (interpolation & ~INTER_MAX) == 0,
             "interpolation must be an INTER_* value (remap takes no WARP_* flags)");
    const int mode = borderModeOf(borderMode);
    checkParams(params);
    CV_Check(params.filter, params.filter != FILTER_PREFILTER,
             "FILTER_PREFILTER blurs a whole call alike, for warpAffine and warpPerspective; remap's footprints vary "
             "from pixel to pixel: use FILTER_GAUSSIAN");
    // dst is written while the map is read.
    CV_Assert(dst.getObj() != map1.getObj() && dst.getObj() != map2.getObj() && "dst must not be one of the maps");
    checkMaps(map1, map2);
    return RemapCall{map1.getMat(), map2.getMat(), interpolationOf(interpolation), mode};
}

template <class Source>
void render(const Source& src, OutputArray dst, const RemapCall& call, const Scalar& borderValue,
            const WarpParams& params) {
    const Mat& image = levelZero(src);
    checkLinearLight(params, image.type());
    if (params.linearLight && call.interpolation != INTER_NEAREST) {
        WarpParams linearParams = params;
        linearParams.linearLight = false;
        return warpInLinearLight(image, dst, call.map1.size(), call.borderMode, borderValue,
                                 [&](const Mat& linear, Mat& linearDst, const Scalar& linearBorderValue) {
                                     render(linear, linearDst, call, linearBorderValue, linearParams);
                                 });
    }
    if (call.interpolation == INTER_NEAREST)
        return renderNearest(image, *remapPoints(call.map1, call.map2, image.type()), dst, call.map1.size(),
                             call.borderMode, borderValue);
    const RemapFootprints footprints(pointMap(call.map1, call.map2), image.size(), call.borderMode);
    renderWarp(pyramidOf(src), footprints, dst, call.map1.size(), call.interpolation, call.borderMode, borderValue,
               params);
}

} // namespace

void remap(const Mipmap& src, OutputArray dst, InputArray map1, InputArray map2, int interpolation, int borderMode,
           const Scalar& borderValue, const WarpParams& params) {
    render(src, dst, prepare(dst, map1, map2, interpolation, borderMode, params), borderValue, params);
}

void remap(InputArray src, OutputArray dst, InputArray map1, InputArray map2, int interpolation, int borderMode,
           const Scalar& borderValue, const WarpParams& params) {
    render(checkedSource(src, interpolation), dst, prepare(dst, map1, map2, interpolation, borderMode, params), borderValue, params);
}

} // namespace mipwarp
} // namespace cv
