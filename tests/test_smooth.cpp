// FILTER_EWA, the smooth mode: analytic facts of its kernel (a symmetric
// weighting of one level, normalised), and its block kernel against its row scan.
#include "random_footprints.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

namespace mw = cv::mipwarp;
using namespace mipwarp_test;

namespace {

mw::WarpParams smooth() {
    mw::WarpParams p;
    p.filter = mw::FILTER_EWA;
    return p;
}

// Minifying maps of every kind: uniform, anisotropic, rotated, perspective.
const cv::Matx33d kMinifying[] = {
    shrinkBy(3.0),
    cv::Matx33d(0.2, 0.05, 3, -0.02, 0.45, 2, 0, 0, 1),
    cv::Matx33d(0.3, 0.1, 1, -0.1, 0.3, 4, 0.0004, 0.0008, 1),
    groundPlane(cv::Size(40, 30), 20, 25, 30),
};

} // namespace

// A normalised sum of weights that are all positive, relative to a texel of
// the constant (weighted_sum-inl.h): the constant itself, to the bit, in every depth.
TEST(SmoothMode, ConstantStaysConstantExactly) {
    for (const int type : {CV_8UC3, CV_16UC1, CV_32FC1, CV_32FC4, CV_64FC1}) {
        const cv::Scalar value(0.37 * (CV_MAT_DEPTH(type) == CV_8U ? 255 : CV_MAT_DEPTH(type) == CV_16U ? 65535 : 1));
        const cv::Mat src(96, 128, type, cv::Scalar::all(value[0]));
        for (const auto& M : kMinifying)
            for (const int border : {cv::BORDER_REPLICATE, cv::BORDER_WRAP}) {
                cv::Mat dst;
                mw::warpPerspective(src, dst, M, cv::Size(40, 30), cv::INTER_LINEAR, border, cv::Scalar(), smooth());
                EXPECT_EQ(maxDiff(dst, cv::Mat(dst.size(), dst.type(), cv::Scalar::all(value[0]))), 0)
                    << "type " << type << " border " << border;
            }
    }
}

// The kernel depends on the ellipse alone, which a mirror maps to its mirror:
// warping the mirrored image by the mirrored map mirrors the result.
TEST(SmoothMode, MirrorSymmetric) {
    const cv::Mat src = randomImage(cv::Size(128, 96), CV_32FC1, 3);
    cv::Mat flipped;
    cv::flip(src, flipped, 1);
    const cv::Size dsize(40, 30);
    // x -> w - 1 - x on either side.
    const cv::Matx33d flipSrc(-1, 0, src.cols - 1, 0, 1, 0, 0, 0, 1), flipDst(-1, 0, dsize.width - 1, 0, 1, 0, 0, 0, 1);
    for (const auto& M : kMinifying) {
        cv::Mat dst, mirrored, expected;
        mw::warpPerspective(src, dst, M, dsize, cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(), smooth());
        mw::warpPerspective(flipped, mirrored, flipDst * M * flipSrc, dsize, cv::INTER_LINEAR, cv::BORDER_REFLECT,
                            cv::Scalar(), smooth());
        cv::flip(dst, expected, 1);
        // The same texels and weights, summed in mirrored order, from quads
        // computed on the other side: float rounding (measured: 2.2e-6).
        EXPECT_LE(maxDiff(mirrored, expected), 1e-5);
    }
}

// On a 2^k shrink the pixel's centre lies on a texel centre or halfway
// between of the level read, the ellipse is a circle, and the texels inside
// it are symmetric about the centre: the mean of a linear ramp under any
// symmetric weights is the ramp at the centre. Levels of a ramp are ramps
// (box means), so away from the border the shrink is the ramp, sampled.
TEST(SmoothMode, PowerOfTwoShrinkOfARampIsTheRamp) {
    cv::Mat src(256, 256, CV_32FC1);
    for (int y = 0; y < src.rows; ++y)
        for (int x = 0; x < src.cols; ++x) src.at<float>(y, x) = 0.001f * x + 0.0023f * y + 0.1f;
    for (int k = 1; k <= 4; ++k) {
        const int n = 1 << k;
        cv::Mat dst;
        mw::warpPerspective(src, dst, shrinkBy(n), src.size() / n, cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(),
                            smooth());
        const int margin = 32 / n + 1; // the ellipse's reach, a few level-0 texels times 2^k, in pixels
        double worst = 0;
        for (int y = margin; y < dst.rows - margin; ++y)
            for (int x = margin; x < dst.cols - margin; ++x) {
                const double u = n * x + (n - 1) / 2.0, v = n * y + (n - 1) / 2.0; // the pixel's centre in the source
                worst = std::max(worst, std::abs(dst.at<float>(y, x) - (0.001 * u + 0.0023 * v + 0.1)));
            }
        EXPECT_LE(worst, 2e-6) << "shrink " << n; // float rounding of sums of about 100 terms near 0.5
    }
}

// The smooth pixel is a Gaussian of about a pixel: a 2^k shrink is close to
// the box mean of cv::resize(INTER_AREA) on a smooth image, but wider.
TEST(SmoothMode, PowerOfTwoShrinkIsCloseToTheAreaMean) {
    cv::Mat src(128, 128, CV_32FC1);
    for (int y = 0; y < src.rows; ++y)
        for (int x = 0; x < src.cols; ++x) src.at<float>(y, x) = (float)(0.5 + 0.4 * std::sin(x * 0.07 + y * 0.03));
    cv::Mat dst, area;
    mw::warpPerspective(src, dst, shrinkBy(4), src.size() / 4, cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(),
                        smooth());
    cv::resize(src, area, src.size() / 4, 0, 0, cv::INTER_AREA);
    EXPECT_LE(maxDiff(dst, area), 0.03);
}

namespace {

// The block kernel, taken by ellipses inside their level, against the row
// scan on the same footprints, on every build this CPU runs: the same texels
// and weights, summed in another order, so equal to float rounding.
template <typename T, int CN>
void expectSmoothBlocksMatchRows() {
    cv::Mat src(97, 131, CV_MAKETYPE(cv::DataType<T>::depth, CN));
    cv::randu(src, 0, 255);
    const mw::Mipmap pyramid(src);
    const mw::FilterSetup setup(smooth(), cv::INTER_LINEAR);
    cv::RNG rng(13);
    // Reordering a float sum of at most the budget's ~130 terms: 130 * 6e-8
    // of full scale.
    for (const auto& build : blocksAgainstRows(pyramid, setup, randomFootprints(rng, 4000, 0.0f)))
        EXPECT_LE(build.second, 1e-5f * 255) << build.first << " CN " << CN;
}

} // namespace

TEST(SmoothMode, BlocksMatchTheRowScan) {
    expectSmoothBlocksMatchRows<uchar, 1>();
    expectSmoothBlocksMatchRows<uchar, 3>();
    expectSmoothBlocksMatchRows<uchar, 4>();
    expectSmoothBlocksMatchRows<ushort, 2>();
    expectSmoothBlocksMatchRows<float, 1>();
    expectSmoothBlocksMatchRows<float, 3>();
}
