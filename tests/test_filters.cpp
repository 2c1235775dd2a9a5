// What each filter computes: exact 2^k shrinks against the pyramid and
// cv::resize(INTER_AREA), magnification against cv::warpPerspective, and the
// paper's level of detail (Eq. 1).
#include "test_util.hpp"

#include <opencv2/imgproc.hpp>

using namespace mipwarp_test;
namespace mw = cv::mipwarp;

namespace {
mw::WarpParams gaussian(float alpha, int lod = mw::LOD_AREA, int texels = 32) {
    mw::WarpParams p;
    p.alpha = alpha;
    p.lod = lod;
    p.texels = texels;
    return p;
}
} // namespace

// The paper's filter with a box (alpha = 0) over an exact 2^k x 2^k footprint
// averages exactly the level-0 block, i.e. the pyramid's level k and
// cv::resize(INTER_AREA).
TEST(GaussianFilter, PaperBoxOverPowerOfTwoShrinkIsTheAreaMean) {
    const cv::Mat src = randomImage(cv::Size(128, 128), CV_32FC3);
    const mw::Mipmap pyr(src);
    for (int k = 1; k <= 5; ++k) {
        const int s = 1 << k;
        cv::Mat dst, area;
        mw::warpPerspective(pyr, dst, shrinkBy(s), src.size() / s, cv::INTER_LINEAR, cv::BORDER_REFLECT,
                            cv::Scalar(), gaussian(0.f, mw::LOD_PAPER));
        cv::resize(src, area, src.size() / s, 0, 0, cv::INTER_AREA);
        EXPECT_LE(maxDiff(dst, area), 1e-5) << "shrink " << s;
        EXPECT_LE(maxDiff(dst, pyr.level(k)), 1e-5) << "shrink " << s;
    }
}

// LOD_AREA over an exact 2^k shrink: the finest level l at which the square
// footprint holds at most 32 texels (n = 2^(k-l) texels a side, n^2 <= 32)
// and, on it, the mean of the bilinear reconstruction over the square. Per
// axis the tents of the n texels inside contribute 7/8 (the two at the edges)
// or 1, and the two neighbours outside 1/8: the weights
// [1/8, 7/8, 1, ..., 1, 7/8, 1/8] / n, exact for an axis-aligned square.
TEST(GaussianFilter, TentCoverOverPowerOfTwoShrinkIsTheBilinearMean) {
    const cv::Mat src = randomImage(cv::Size(128, 128), CV_32FC1);
    const mw::Mipmap pyr(src);
    for (int k = 1; k <= 5; ++k) {
        const int l = std::max(0, k - 2), n = 1 << (k - l);
        std::vector<float> w(n + 2, 1.0f / n);
        w.front() = w.back() = 0.125f / n;
        w[1] = w[n] = 0.875f / n;
        const cv::Mat& level = pyr.level(l);
        cv::Mat expected(src.size() / (1 << k), CV_32FC1);
        for (int y = 0; y < expected.rows; ++y)
            for (int x = 0; x < expected.cols; ++x) {
                double sum = 0;
                for (int j = 0; j < n + 2; ++j)
                    for (int i = 0; i < n + 2; ++i) {
                        const int u = cv::borderInterpolate(x * n - 1 + i, level.cols, cv::BORDER_REFLECT);
                        const int v = cv::borderInterpolate(y * n - 1 + j, level.rows, cv::BORDER_REFLECT);
                        sum += w[i] * w[j] * level.at<float>(v, u);
                    }
                expected.at<float>(y, x) = (float)sum;
            }
        cv::Mat dst;
        mw::warpPerspective(pyr, dst, shrinkBy(1 << k), expected.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT,
                            cv::Scalar(), gaussian(0.f, mw::LOD_AREA));
        EXPECT_LE(maxDiff(dst, expected), 1e-5) << "shrink " << (1 << k) << " level " << l;
    }
}

TEST(GaussianFilter, DefaultWeightsStayCloseToTheAreaMean) {
    // A smooth image: the default filter differs from the box mean of the
    // pixels only by the bilinear tent's reach of half a texel beyond the
    // footprint, which on the outermost pixels reads the constant border.
    cv::Mat src(256, 256, CV_8UC1);
    for (int y = 0; y < src.rows; ++y)
        for (int x = 0; x < src.cols; ++x)
            src.at<uchar>(y, x) = cv::saturate_cast<uchar>(128 + 100 * std::sin(x * 0.05) * std::cos(y * 0.04));
    for (int s : {4, 8}) {
        cv::Mat dst, area;
        mw::warpPerspective(src, dst, shrinkBy(s), src.size() / s);
        cv::resize(src, area, src.size() / s, 0, 0, cv::INTER_AREA);
        const cv::Rect interior(1, 1, dst.cols - 2, dst.rows - 2);
        EXPECT_LE(maxDiff(dst(interior), area(interior)), 1) << "shrink " << s;
    }
}

TEST(TrilinearFilter, PowerOfTwoShrinkReadsThePyramidLevel) {
    const cv::Mat src = randomImage(cv::Size(64, 64), CV_8UC4);
    const mw::Mipmap pyr(src);
    mw::WarpParams p;
    p.filter = mw::FILTER_TRILINEAR;
    for (int k = 1; k <= 4; ++k) {
        cv::Mat dst;
        mw::warpPerspective(pyr, dst, shrinkBy(1 << k), src.size() / (1 << k), cv::INTER_LINEAR,
                            cv::BORDER_REFLECT, cv::Scalar(), p);
        EXPECT_EQ(maxDiff(dst, pyr.level(k)), 0) << "level " << k;
    }
}

TEST(EwaFilter, PowerOfTwoShrinkIsCloseToTheAreaMean) {
    cv::Mat src(128, 128, CV_32FC1);
    for (int y = 0; y < src.rows; ++y)
        for (int x = 0; x < src.cols; ++x) src.at<float>(y, x) = (float)(0.5 + 0.4 * std::sin(x * 0.07 + y * 0.03));
    mw::WarpParams p;
    p.filter = mw::FILTER_EWA;
    cv::Mat dst, area;
    mw::warpPerspective(src, dst, shrinkBy(4), src.size() / 4, cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(), p);
    cv::resize(src, area, src.size() / 4, 0, 0, cv::INTER_AREA);
    EXPECT_LE(maxDiff(dst, area), 0.03); // its radius-1 Gaussian is wider than the box
}

// Under magnification each filter hands over to the interpolation flag and
// matches cv::warpPerspective (whose coordinates are quantised to 1/32 pixel).
TEST(Magnification, MatchesCvWarpPerspectiveForEachInterpolation) {
    const cv::Mat src = randomImage(cv::Size(24, 20), CV_8UC3);
    const cv::Matx33d zoom(2.5, 0.3, 1.2, -0.2, 2.4, 0.7, 0.0005, 0.0002, 1);
    const cv::Rect interior(8, 8, 40, 30); // away from the border, where OpenCV's own rules differ
    for (int filter : {mw::FILTER_GAUSSIAN, mw::FILTER_TRILINEAR, mw::FILTER_EWA})
        for (int interp : {cv::INTER_NEAREST, cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4}) {
            mw::WarpParams p;
            p.filter = filter;
            cv::Mat ours, theirs;
            mw::warpPerspective(src, ours, zoom, cv::Size(56, 46), interp, cv::BORDER_REFLECT, cv::Scalar(), p);
            cv::warpPerspective(src, theirs, zoom, cv::Size(56, 46), interp, cv::BORDER_REFLECT);
            cv::Mat diff;
            cv::absdiff(ours(interior), theirs(interior), diff);
            // Nearest: ties at rounding may pick the neighbour on a handful of pixels.
            const double tol = interp == cv::INTER_NEAREST ? 255 : interp == cv::INTER_LINEAR ? 6 : 12;
            EXPECT_LE(cv::norm(diff, cv::NORM_INF), tol) << "filter " << filter << " interp " << interp;
            EXPECT_LE(cv::mean(diff)[0], 1.5) << "filter " << filter << " interp " << interp;
        }
}

// Eq. 1 at M = 16: a footprint whose bounding box is 16 texels on its long
// side reads level floor(log2(16 / 4)) = 2; a box filter there averages
// exactly the 4x4 level-2 texels of a 4x4-aligned 16x16 footprint.
TEST(GaussianFilter, PaperLevelOfDetailFollowsEquationOne) {
    const cv::Mat src = randomImage(cv::Size(128, 128), CV_32FC1);
    const mw::Mipmap pyr(src);
    cv::Mat dst, area;
    mw::warpPerspective(pyr, dst, shrinkBy(16), cv::Size(8, 8), cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(),
                        gaussian(0.f, mw::LOD_PAPER, 16));
    EXPECT_LE(maxDiff(dst, pyr.level(4)), 1e-5);
}
