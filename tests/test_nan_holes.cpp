// NaN holes in a float source (issue 32: depth maps, elevation rasters): a
// NaN texel reaches only the pixels whose footprint covers it, because the
// pyramid leaves NaN children out of a parent's mean (docs/reliability.md,
// "Defined output"). Each warp runs on every kernels' build this CPU runs.
#include "test_util.hpp"

#include "forced_kernels.hpp"
#include "kernel_builds.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

namespace mw = cv::mipwarp;
using mipwarp_test::ForcedKernels;
using mipwarp_test::groundPlane;
using mipwarp_test::kFilters;
using mipwarp_test::randomImage;
using mipwarp_test::shrinkBy;
using mipwarp_test::withFilter;

namespace {

const float kNaNf = std::numeric_limits<float>::quiet_NaN();

int nanCount(const cv::Mat& m) {
    const cv::Mat flat = m.reshape(1);
    int n = 0;
    for (int y = 0; y < flat.rows; ++y)
        for (int x = 0; x < flat.cols; ++x) n += std::isnan(flat.at<float>(y, x));
    return n;
}

//! Calls f(build name) under each build this CPU runs.
template <typename F>
void forEachBuild(F f) {
    for (const mw::KernelBuild& b : mw::kernelBuilds()) {
        if (!b.supported) continue;
        const ForcedKernels forced(b.name);
        f(b.name);
    }
}

// Whether the footprint of destination pixel (x, y) under the
// destination-to-source map `toSrc` can reach `patch`: its quad's bounding
// box, widened on each side by twice its longer side and 2 texels (a level
// whose texels are up to the footprint's side, a tap of the level above, the
// bilinear tent), meets the patch. A quad with a corner at or behind the line
// at infinity reaches none: it gets the texture's mean (docs/reliability.md),
// the top level's texel.
bool canReach(const cv::Matx33d& toSrc, int x, int y, const cv::Rect& patch) {
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (const double dx : {-0.5, 0.5})
        for (const double dy : {-0.5, 0.5}) {
            const cv::Vec3d p = toSrc * cv::Vec3d(x + dx, y + dy, 1);
            if (!(p[2] > 0)) return false;
            x0 = std::min(x0, p[0] / p[2]), x1 = std::max(x1, p[0] / p[2]);
            y0 = std::min(y0, p[1] / p[2]), y1 = std::max(y1, p[1] / p[2]);
        }
    const double grow = 2 * std::max(x1 - x0, y1 - y0) + 2;
    return x1 + grow >= patch.x && x0 - grow <= patch.x + patch.width - 1 && y1 + grow >= patch.y &&
           y0 - grow <= patch.y + patch.height - 1;
}

} // namespace

// Issue 32's scene: a 10x10 NaN patch in a 512^2 texture on a ground plane
// seen to the horizon (BORDER_REPLICATE), so that the view minifies without
// bound toward its top. Before the pyramid left NaN children out, the patch
// made the texel above it NaN on every level, the 1x1 top (the texture's
// mean) included, and so every pixel that read one: 24% of the view, against
// cv2's 74. Now a pixel whose footprint cannot reach the patch is finite, and
// the NaN pixels are few: cv2's INTER_LINEAR count (a 2x2 tap per pixel)
// times the factor of a footprint's reach.
TEST(NaNHoles, GroundPlanePatchStaysLocal) {
    cv::Mat src = randomImage(cv::Size(512, 512), CV_32FC1);
    const cv::Rect patch(250, 130, 10, 10);
    src(patch).setTo(kNaNf);
    const cv::Size dsize(480, 300);
    // The texture's columns centred under the camera, its rows running away
    // from it; the horizon 80 rows below the view's top.
    const cv::Matx33d M = groundPlane(dsize, 20, 15, 300) * cv::Matx33d(1, 0, -256, 0, 1, 0, 0, 0, 1);
    const cv::Matx33d toSrc = M.inv();
    cv::Mat linear;
    cv::warpPerspective(src, linear, M, dsize, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    const int cvCount = nanCount(linear);
    ASSERT_GT(cvCount, 0) << "the patch is in view";
    int reachable = 0;
    for (int y = 0; y < dsize.height; ++y)
        for (int x = 0; x < dsize.width; ++x) reachable += canReach(toSrc, x, y, patch);
    // The footprint reach's factor: of the order of the footprint's area in
    // pixels at the patch, widened as canReach widens it.
    ASSERT_LT(reachable, 30 * cvCount) << "the bound below is tight enough to mean something";
    forEachBuild([&](const char* build) {
        for (const int filter : kFilters) {
            cv::Mat dst;
            mw::warpPerspective(src, dst, M, dsize, cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(),
                                withFilter(filter));
            const int count = nanCount(dst);
            EXPECT_LE(count, reachable) << build << ", filter " << filter << ", cv2 " << cvCount;
            for (int y = 0; y < dsize.height; ++y)
                for (int x = 0; x < dsize.width; ++x) {
                    if (!canReach(toSrc, x, y, patch)) {
                        ASSERT_TRUE(std::isfinite(dst.at<float>(y, x)))
                            << build << ", filter " << filter << ": pixel " << x << ", " << y << " of "
                            << count << " NaN";
                    }
                }
        }
    });
}

// Issue 32's second case: 0.1% of a 1024^2 texture's texels NaN, scattered,
// shrunk 8x. An 8x shrink's footprint is 8 texels a side, which every filter
// reads on level 1 or above (at most M = 32 texels, or 4 M in EWA's disc),
// so a pixel can be NaN only where a texel of level 1 or above is NaN that
// its footprint reaches: at most the 3x3 pixels around it, whose 8-texel
// footprints, widened by a tap of 2 and a level above, reach it. A texel of
// level 1 is NaN only where all four of its children are, and one above only
// where all of level 1's texels it covers are: with the NaN scattered
// independently, about 1e-12 of the 2x2 blocks, none in this texture; so the
// shrink holds no NaN. Before, 13.4% of it was NaN (cv2's INTER_AREA: 6.2%,
// each pixel with a NaN among its 64 texels).
TEST(NaNHoles, ScatteredNaNShrunkEightTimes) {
    cv::Mat src = randomImage(cv::Size(1024, 1024), CV_32FC1);
    cv::RNG rng(32);
    const int holes = (int)src.total() / 1000;
    for (int i = 0; i < holes; ++i) src.at<float>(rng.uniform(0, src.rows), rng.uniform(0, src.cols)) = kNaNf;
    // The source's 2x2 blocks of level 1's texels that are wholly NaN: only
    // there, and in the texels above them, is a texel of level 1 or above NaN.
    int nanBlocks = 0;
    for (int y = 0; y < src.rows; y += 2)
        for (int x = 0; x < src.cols; x += 2)
            nanBlocks += std::isnan(src.at<float>(y, x)) && std::isnan(src.at<float>(y, x + 1)) &&
                         std::isnan(src.at<float>(y + 1, x)) && std::isnan(src.at<float>(y + 1, x + 1));
    const int bound = 9 * nanBlocks;
    const cv::Size dsize(128, 128);
    const cv::Mat M = cv::Mat(shrinkBy(8)).rowRange(0, 2);
    forEachBuild([&](const char* build) {
        for (const int filter : kFilters) {
            cv::Mat dst;
            mw::warpAffine(src, dst, M, dsize, cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(),
                           withFilter(filter));
            EXPECT_LE(nanCount(dst), bound) << build << ", filter " << filter << ", " << nanBlocks
                                            << " 2x2 blocks wholly NaN";
        }
    });
}
