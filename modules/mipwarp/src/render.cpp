// The dispatcher, compiled once: the call's filter setup and destination,
// images of more than 4 channels in groups, and the kernels' build chosen
// once per call.
#include "render.hpp"

#include "channels.hpp"
#include "destination.hpp"
#include "filter_setup.hpp"
#include "kernel_builds.hpp"
#include "opencv_interpolation.hpp"

#include <vector>

namespace cv {
namespace mipwarp {
namespace {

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
                const WarpPlan* plan, bool regionFilled) {
    FilterSetup setup(params, interpolation);
    if (plan) setup.interpolated = plan->openCVRegion();
    setup.affine = footprints.affineMap();
    setup.phaseTables = !exactFilterAsked();
    const RunWarp runWarp = chooseKernels().runWarp;
    const Mat& src = pyramid.level(0);
    if (regionFilled) {
        CV_Assert(_dst.size() == dsize && _dst.type() == src.type() && "a filled region needs dst made for the call");
        const Mat dst = _dst.getMat();
        CV_Assert(!sharesMemory(dst, src) && "a filled region needs dst apart from the source");
    }
    createDestination(_dst, dsize, pyramid.type(), borderMode);
    Mat dst = _dst.getMat();
    renderApartFrom(src, dst, borderMode, [&](Mat& target) {
        if (plan && !regionFilled) warpRegionByOpenCV(src, target, *plan, borderValue);
        if (target.channels() > 4)
            return runGroups(runWarp, pyramid, footprints, target, borderMode, borderValue, setup);
        runWarp(pyramid, footprints, target, borderMode, borderValue, setup);
    });
}

void renderByOpenCV(const Mat& src, const WarpPlan& plan, OutputArray _dst, const Scalar& borderValue) {
    createDestination(_dst, plan.dsize(), src.type(), plan.borderMode());
    Mat dst = _dst.getMat();
    renderApartFrom(src, dst, plan.borderMode(),
                    [&](Mat& target) { warpRegionByOpenCV(src, target, plan, borderValue); });
}

} // namespace mipwarp
} // namespace cv
