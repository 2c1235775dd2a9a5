// FILTER_PREFILTER, the cheap filter (WarpPlan::PATH_PREFILTER): the level
// and Gaussian the plan picks for a footprint, then OpenCV's warp of the
// blurred level: constants stay constant, a magnification is OpenCV's warp to
// the bit, and a grating at Nyquist, which cv::warpAffine aliases, is blurred
// to its mean as the Gaussian's transfer function says.
#include "test_util.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace mipwarp_test;
namespace mw = cv::mipwarp;

namespace {

//! Destination to source: a rotation by `deg` and a shrink by 1 / m (m
//! source texels per destination pixel) about the centre of a 256^2 image.
cv::Matx23d shrinkingBy(double m, double deg) {
    const double c = m * std::cos(deg * CV_PI / 180), s = m * std::sin(deg * CV_PI / 180);
    return cv::Matx23d(c, -s, 127.5 - c * 127.5 + s * 127.5, s, c, 127.5 - s * 127.5 - c * 127.5);
}

mw::WarpPlan planOf(const cv::Matx23d& toSource, int type = CV_8UC3, int border = cv::BORDER_REFLECT_101) {
    return mw::WarpPlan(cv::Size(256, 256), type, cv::Mat(toSource), cv::Size(256, 256),
                        cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, border, withFilter(mw::FILTER_PREFILTER), true);
}

cv::Mat prefiltered(const cv::Mat& src, const cv::Matx23d& toSource, int border = cv::BORDER_REFLECT_101) {
    cv::Mat dst;
    mw::warpAffine(src, dst, cv::Mat(toSource), src.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, border,
                   cv::Scalar(), withFilter(mw::FILTER_PREFILTER));
    return dst;
}

} // namespace

TEST(Prefilter, ThePlanPicksTheLevelAndTheGaussianOfTheFootprint) {
    // A rotation at 1 / m: extents m^2 along both axes; level 0 below m = 4,
    // else floor(log2 (m / 2)), and sigma^2 = 0.3 (m^2 / 4^k - 1)^0.35 there.
    for (const double deg : {0.0, 17.0, 45.0})
        for (const double m : {0.8, 1.0, 1.25, 1.6, 2.5, 5.0, 9.0}) {
            const mw::WarpPlan plan = planOf(shrinkingBy(m, deg));
            ASSERT_EQ(plan.path(), mw::WarpPlan::PATH_PREFILTER);
            const int k = m >= 4 ? (int)std::floor(std::log2(m / 2)) : 0;
            EXPECT_EQ(plan.prefilterLevel(), k) << "m " << m;
            const double expected = std::sqrt(0.3 * std::pow(std::max(0.0, m * m / std::pow(4.0, k) - 1), 0.35));
            for (int axis = 0; axis < 2; ++axis)
                EXPECT_NEAR(plan.prefilterSigma()[axis], expected, 1e-9) << "m " << m << " deg " << deg;
            EXPECT_EQ(plan.openCVRegion(), cv::Rect(0, 0, 256, 256));
        }
    // A footprint 10^12 texels long and one wide: level 0, and the widest
    // Gaussian along it, 32 texels (its reach bounded for any map).
    const mw::WarpPlan sliver(cv::Size(256, 256), CV_8UC1, cv::Mat(cv::Matx23d(1e12, 0, 0, 0, 1.5, 0)),
                              cv::Size(4, 4), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE,
                              withFilter(mw::FILTER_PREFILTER), true);
    EXPECT_EQ(sliver.prefilterLevel(), 0);
    EXPECT_EQ(sliver.prefilterSigma()[0], 32.0);
    EXPECT_NEAR(sliver.prefilterSigma()[1], std::sqrt(0.3 * std::pow(1.25, 0.35)), 1e-12);
    cv::Mat out;
    mw::warpAffine(cv::Mat(256, 256, CV_8UC1, cv::Scalar(7)), out, cv::Mat(cv::Matx23d(1e12, 0, 0, 0, 1.5, 0)),
                   cv::Size(4, 4), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE, cv::Scalar(),
                   withFilter(mw::FILTER_PREFILTER));
    EXPECT_EQ(out.size(), cv::Size(4, 4));
    EXPECT_THROW(mw::remap(cv::Mat(4, 4, CV_8UC1), cv::noArray(), cv::Mat(4, 4, CV_32FC2, cv::Scalar(1, 1)),
                           cv::Mat(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(),
                           withFilter(mw::FILTER_PREFILTER)),
                 cv::Exception);
}

TEST(Prefilter, AConstantStaysConstantUnderEveryExtendingBorder) {
    const cv::Mat src(256, 256, CV_8UC3, cv::Scalar(200, 17, 90));
    for (const int border : {cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101, cv::BORDER_WRAP})
        for (const double m : {1.3, 2.0, 6.0})
            EXPECT_EQ(maxDiff(prefiltered(src, shrinkingBy(m, 30), border), src), 0) << "border " << border;
}

TEST(Prefilter, AMagnificationIsOpenCVsWarpToTheBit) {
    const cv::Mat src = randomImage(cv::Size(256, 256), CV_8UC3, 3);
    const cv::Matx23d M = shrinkingBy(0.7, 20);
    cv::Mat openCVs;
    cv::warpAffine(src, openCVs, cv::Mat(M), src.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_REFLECT_101);
    EXPECT_EQ(maxDiff(prefiltered(src, M), openCVs), 0);
}

TEST(Prefilter, AGratingAtNyquistIsBlurredToItsMean) {
    // A checkerboard of single texels holds only frequency (1/2, 1/2) cycles
    // per texel, amplitude 127.5, which the blur's kernel w (OpenCV's sampled
    // Gaussian, getGaussianKernel) multiplies by T = (sum_i (-1)^i w_i)^2, and
    // the bilinear by at most 1: the output is its mean, 127.5, within
    // 127.5 T and the rounding, where cv::warpAffine's bilinear aliases it.
    cv::Mat src(256, 256, CV_8UC1);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) src.at<uchar>(y, x) = (x + y) % 2 ? 255 : 0;
    const cv::Matx23d M = shrinkingBy(2.0, 10);
    const double sigma = planOf(M, CV_8UC1, cv::BORDER_WRAP).prefilterSigma()[0];
    const int r = (int)std::ceil(3 * sigma);
    const cv::Mat w = cv::getGaussianKernel(2 * r + 1, sigma, CV_64F);
    double t = 0;
    for (int i = 0; i < w.rows; ++i) t += (i % 2 ? -1 : 1) * w.at<double>(i);
    const double bound = 127.5 * t * t + 0.5;
    cv::Mat ours, linear;
    cv::warpAffine(src, linear, cv::Mat(M), src.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_WRAP);
    ours = prefiltered(src, M, cv::BORDER_WRAP);
    double lo, hi;
    cv::minMaxLoc(ours, &lo, &hi);
    EXPECT_GE(lo, 127.5 - bound);
    EXPECT_LE(hi, 127.5 + bound);
    EXPECT_LT(bound, 10.0) << "the kernel attenuates the grating";
    cv::Scalar mean, deviation;
    cv::meanStdDev(linear, mean, deviation);
    EXPECT_GT(deviation[0], 20.0) << "not vacuous: the bilinear aliases";
}
