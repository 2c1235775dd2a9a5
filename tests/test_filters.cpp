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
            if (interp == cv::INTER_NEAREST) {
                // The same texel but for ties at rounding, at most 1% of the pixels (measured: none).
                cv::Mat differs;
                cv::transform(diff, differs, cv::Matx13f(1, 1, 1));
                EXPECT_LE(cv::countNonZero(differs), interior.area() / 100) << "filter " << filter;
                continue;
            }
            // cv::warpPerspective rounds coordinates to 1/32 pixel (measured: at most 5 and 6).
            const double tol = interp == cv::INTER_LINEAR ? 6 : 12;
            EXPECT_LE(cv::norm(diff, cv::NORM_INF), tol) << "filter " << filter << " interp " << interp;
            EXPECT_LE(cv::mean(diff)[0], 1.5) << "filter " << filter << " interp " << interp;
        }
}

// Eq. 1 picks level floor(log2(side / sqrt(M))) for a footprint whose bounding
// box is `side` texels on its long side: for a 10x10 footprint, 3, 2, 1 and 0 at
// M = 1, 4, 16 and 64. With a box (alpha = 0) the pixel is the mean of that
// level's texels whose centres lie inside the footprint; the footprints are
// offset from the levels' grids so that each level gives a visibly different
// mean (by 0.04 at least, checked to 0.01), and so that no texel centre lies
// on an edge (checked).
TEST(GaussianFilter, PaperLevelOfDetailFollowsEquationOne) {
    const cv::Mat src = randomImage(cv::Size(128, 128), CV_32FC1);
    const mw::Mipmap pyr(src);
    const double s = 10, t = 3.3; // destination pixel x covers source [s x + t - s/2, s x + t + s/2]
    const cv::Matx33d toSource(s, 0, t, 0, s, t, 0, 0, 1);
    const cv::Rect interior(1, 1, 11, 11); // the pixels whose footprint lies inside the source
    // The box mean on level k of every interior pixel.
    const auto boxMeans = [&](int k) {
        const cv::Mat& level = pyr.level(k);
        const double scale = 1.0 / (1 << k);
        cv::Mat means(interior.size(), CV_32FC1);
        for (int y = 0; y < means.rows; ++y)
            for (int x = 0; x < means.cols; ++x) {
                const auto range = [&](int d) { // the footprint's edges in level-k coordinates (level_of_detail-inl.h toLevel)
                    return cv::Vec2d((s * (d - 0.5) + t + 0.5) * scale - 0.5, (s * (d + 0.5) + t + 0.5) * scale - 0.5);
                };
                const cv::Vec2d u = range(interior.x + x), v = range(interior.y + y);
                double sum = 0;
                int n = 0;
                for (int j = (int)std::ceil(v[0]); j <= v[1]; ++j)
                    for (int i = (int)std::ceil(u[0]); i <= u[1]; ++i) {
                        sum += level.at<float>(j, i);
                        ++n;
                    }
                for (double edge : {u[0], u[1], v[0], v[1]})
                    EXPECT_GT(std::abs(edge - std::round(edge)), 1e-3) << "a texel centre on an edge, level " << k;
                means.at<float>(y, x) = (float)(sum / n);
            }
        return means;
    };
    for (const auto& [texels, level] : {std::pair<int, int>{1, 3}, {4, 2}, {16, 1}, {64, 0}}) {
        cv::Mat dst;
        mw::warpPerspective(pyr, dst, toSource, cv::Size(12, 12), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                            cv::BORDER_REFLECT, cv::Scalar(), gaussian(0.f, mw::LOD_PAPER, texels));
        const cv::Mat expected = boxMeans(level);
        EXPECT_LE(maxDiff(dst(interior), expected), 1e-5) << "M " << texels << " level " << level;
        for (int other : {level - 1, level + 1})
            if (other >= 0) {
                EXPECT_GT(maxDiff(boxMeans(other), expected), 0.01) << "levels " << level << ", " << other;
            }
    }
}
