// The dispatcher, compiled once: the call's filter setup and destination,
// images of more than 4 channels in groups, and the kernels' build chosen
// once per call.
#include "render.hpp"

#include "channels.hpp"
#include "destination.hpp"
#include "filter_setup.hpp"
#include "kernel_builds.hpp"

#include <cstdlib>
#include <vector>

namespace cv {
namespace mipwarp {
namespace {

//! MIPWARP_FILTER=EXACT: the default filter's exact weights at every pixel,
//! no phase tables (for measuring the tables against their oracle).
bool exactFilterAsked() {
    const char* asked = std::getenv("MIPWARP_FILTER");
    return asked && toUpperCase(asked) == "EXACT";
}

//! Channels c0 .. c0 + n - 1 of m, as an image of their own.
Mat channelsOf(const Mat& m, int c0, int n) {
    Mat part(m.size(), CV_MAKETYPE(m.depth(), n));
    copyChannels(m, c0, part, 0, n);
    return part;
}

// More than 4 channels: groups of 4 (the last one fewer), each warped as an
// image of its own, which is each channel warped alone since channels never
// mix; channel c takes borderValue[c % 4] as in cv2, so every group takes
// borderValue itself.
void runGroups(RunWarp runWarp, const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst,
               int borderMode, const Scalar& borderValue, const FilterSetup& setup) {
    for (int c0 = 0; c0 < dst.channels(); c0 += 4) {
        const int n = std::min(4, dst.channels() - c0);
        std::vector<Mat> levels;
        for (int k = 0; k < pyramid.levels(); ++k) levels.push_back(channelsOf(pyramid.level(k), c0, n));
        Mat part = borderMode == BORDER_TRANSPARENT ? channelsOf(dst, c0, n) : Mat(dst.size(), levels[0].type());
        runWarp(Mipmap::fromLevels(levels), footprints, part, borderMode, borderValue, setup);
        copyChannels(part, 0, dst, c0, n);
    }
}

} // namespace

void renderWarp(const Mipmap& pyramid, const FootprintSource& footprints, OutputArray _dst, Size dsize,
                int interpolation, int borderMode, const Scalar& borderValue, const WarpParams& params,
                const OpenCVInterpolation* first) {
    FilterSetup setup(params, interpolation);
    if (first) setup.interpolated = first->region();
    setup.affine = footprints.affineMap();
    setup.phaseTables = !exactFilterAsked();
    setup.partnerOnOpenCVsGrid = openCVsLinearOnFixedPointGrid();
    const RunWarp runWarp = chooseKernels().runWarp;
    createDestination(_dst, dsize, pyramid.type());
    Mat dst = _dst.getMat();
    renderApartFrom(pyramid.level(0), dst, borderMode, [&](Mat& target) {
        if (first) first->render(pyramid.level(0), target);
        if (target.channels() > 4)
            return runGroups(runWarp, pyramid, footprints, target, borderMode, borderValue, setup);
        runWarp(pyramid, footprints, target, borderMode, borderValue, setup);
    });
}

void renderByOpenCV(const Mat& src, const OpenCVInterpolation& warp, OutputArray _dst, Size dsize, int borderMode) {
    createDestination(_dst, dsize, src.type());
    Mat dst = _dst.getMat();
    renderApartFrom(src, dst, borderMode, [&](Mat& target) { warp.render(src, target); });
}

} // namespace mipwarp
} // namespace cv
