// The remap entry points, in the shape of cv::remap: validate the maps, bring
// every accepted format to one CV_32FC2 map of source points (as
// cv::convertMaps does), and hand the footprints read off it to the driver.
#include "arguments.hpp"
#include "remap_footprints.hpp"
#include "warp_driver.hpp"

namespace cv {
namespace mipwarp {
namespace {

// The source point of every destination pixel, from any of cv::remap's map
// formats; a CV_32FC2 map is used in place.
Mat pointMap(InputArray map1, InputArray map2) {
    CV_Assert(!map1.empty() && "map1 is empty");
    CV_Assert(map1.dims() <= 2 && map2.dims() <= 2 && "the maps must be 2-dimensional");
    if (!map2.empty() && map2.size() != map1.size())
        CV_Error(Error::StsUnmatchedSizes, format("map2 (%dx%d) must have the size of map1 (%dx%d)", map2.cols(),
                                                  map2.rows(), map1.cols(), map1.rows()));
    const int t1 = map1.type(), t2 = map2.empty() ? -1 : map2.type();
    if (t1 == CV_32FC2 && t2 == -1) return map1.getMat();
    // Two CV_32FC1 planes, or the fixed-point pair: integer coordinates in
    // CV_16SC2 and the subpixel index (y * INTER_TAB_SIZE + x, in 1/32 of a
    // pixel) in CV_16UC1, or no index for integer maps.
    if ((t1 == CV_32FC1 && t2 == CV_32FC1) || (t1 == CV_16SC2 && (t2 == CV_16UC1 || t2 == -1))) {
        Mat points;
        // convertMaps takes a CV_16SC2 map alone only when told it is for INTER_NEAREST.
        convertMaps(map1, map2, points, noArray(), CV_32FC2, t2 == -1);
        return points;
    }
    CV_Error(Error::StsUnsupportedFormat,
             format("unsupported maps %s and %s: use CV_32FC1 with CV_32FC1, CV_32FC2 with an empty map2, or "
                    "CV_16SC2 with CV_16UC1 or an empty map2 (the fixed-point maps of cv::convertMaps)",
                    typeToString(t1).c_str(), t2 < 0 ? "empty" : typeToString(t2).c_str()));
}

struct RemapCall {
    Mat map;
    int interpolation;
};

RemapCall prepare(OutputArray dst, InputArray map1, InputArray map2, int interpolation, int borderMode,
                  const WarpParams& params) {
    CV_Check(interpolation, (interpolation & ~INTER_MAX) == 0,
             "interpolation must be an INTER_* value (remap takes no WARP_* flags)");
    checkBorder(borderMode);
    checkParams(params);
    // dst is written while the map is read.
    CV_Assert(dst.getObj() != map1.getObj() && dst.getObj() != map2.getObj() && "dst must not be one of the maps");
    return RemapCall{pointMap(map1, map2), interpolationOf(interpolation)};
}

void render(const Mipmap& src, OutputArray dst, const RemapCall& call, int borderMode, const Scalar& borderValue,
            const WarpParams& params) {
    const RemapFootprints footprints(call.map, src.size(), borderMode);
    renderWarp(src, footprints, dst, call.map.size(), call.interpolation, borderMode, borderValue, params);
}

} // namespace

void remap(const Mipmap& src, OutputArray dst, InputArray map1, InputArray map2, int interpolation, int borderMode,
           const Scalar& borderValue, const WarpParams& params) {
    const RemapCall call = prepare(dst, map1, map2, interpolation, borderMode, params);
    render(src, dst, call, borderMode, borderValue, params);
}

void remap(InputArray src, OutputArray dst, InputArray map1, InputArray map2, int interpolation, int borderMode,
           const Scalar& borderValue, const WarpParams& params) {
    checkSource(src);
    const RemapCall call = prepare(dst, map1, map2, interpolation, borderMode, params);
    render(Mipmap(src), dst, call, borderMode, borderValue, params);
}

} // namespace mipwarp
} // namespace cv
