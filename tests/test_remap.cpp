// cv::mipwarp::remap: the map formats, agreement with the warps for maps made
// from a matrix, and seams and invalid entries.
#include "test_util.hpp"

#include <cmath>

namespace {

using cv::mipwarp::WarpParams;
using mipwarp_test::maxDiff;
using mipwarp_test::randomImage;

const int kFilters[] = {cv::mipwarp::FILTER_GAUSSIAN, cv::mipwarp::FILTER_TRILINEAR, cv::mipwarp::FILTER_EWA};

WarpParams withFilter(int filter) {
    WarpParams p;
    p.filter = filter;
    return p;
}

// A CV_32FC1 texture in [0, 1] with detail at every scale: smooth ramps and a
// fine checkerboard that aliases under a shrinking warp unless it is filtered.
cv::Mat texture(cv::Size size) {
    cv::Mat t(size, CV_32FC1);
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            t.at<float>(y, x) = 0.25f + 0.25f * std::sin(0.05f * x) * std::cos(0.07f * y) +
                                0.25f * (((x / 3) + (y / 3)) % 2);
    return t;
}

// The CV_32FC2 map of the destination-to-source homography H over `dsize`.
cv::Mat mapOf(const cv::Matx33d& H, cv::Size dsize) {
    cv::Mat map(dsize, CV_32FC2);
    for (int y = 0; y < dsize.height; ++y)
        for (int x = 0; x < dsize.width; ++x) {
            const cv::Vec3d p = H * cv::Vec3d(x, y, 1.0);
            map.at<cv::Vec2f>(y, x) = cv::Vec2f((float)(p[0] / p[2]), (float)(p[1] / p[2]));
        }
    return map;
}

TEST(Remap, IdentityMapsReturnTheInputExactly) {
    const cv::Mat src = randomImage(cv::Size(53, 37), CV_8UC3);
    cv::Mat mapx(src.size(), CV_32FC1), mapy(src.size(), CV_32FC1);
    for (int y = 0; y < src.rows; ++y)
        for (int x = 0; x < src.cols; ++x) {
            mapx.at<float>(y, x) = (float)x;
            mapy.at<float>(y, x) = (float)y;
        }
    cv::Mat fixed1, fixed2;
    cv::convertMaps(mapx, mapy, fixed1, fixed2, CV_16SC2);
    for (int filter : kFilters)
        for (int interpolation : {cv::INTER_NEAREST, cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4}) {
            cv::Mat dst;
            cv::mipwarp::remap(src, dst, mapx, mapy, interpolation, cv::BORDER_CONSTANT, cv::Scalar(),
                               withFilter(filter));
            EXPECT_EQ(maxDiff(src, dst), 0) << "filter " << filter << " interpolation " << interpolation;
            cv::mipwarp::remap(src, dst, fixed1, fixed2, interpolation, cv::BORDER_REFLECT_101, cv::Scalar(),
                               withFilter(filter));
            EXPECT_EQ(maxDiff(src, dst), 0) << "fixed-point, filter " << filter;
            cv::mipwarp::remap(src, dst, fixed1, cv::noArray(), interpolation, cv::BORDER_REFLECT_101, cv::Scalar(),
                               withFilter(filter));
            EXPECT_EQ(maxDiff(src, dst), 0) << "integer points, filter " << filter;
        }
}

// A perspective view of a plane receding from a 2x to a 4x shrink: remap of
// its map and warpPerspective differ only where the corners, means of map
// entries, miss the projected corners by the homography's second-order term,
// which can move a footprint across the boundary of two pyramid levels.
TEST(Remap, HomographyMapMatchesWarpPerspective) {
    const cv::Mat src = texture(cv::Size(256, 256));
    const cv::Size dsize(64, 64);
    const cv::Matx33d toSource(2.0, 0.2, 3.0, 0.1, 2.0, 2.0, 0.0005, -0.008, 1.0);
    const cv::Mat map = mapOf(toSource, dsize);
    for (int filter : kFilters) {
        cv::Mat viaMap, viaMatrix;
        cv::mipwarp::remap(src, viaMap, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(),
                           withFilter(filter));
        cv::mipwarp::warpPerspective(src, viaMatrix, toSource, dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                                     cv::BORDER_REFLECT, cv::Scalar(), withFilter(filter));
        // On a texture in [0, 1] (measured: at most 0.022, 5e-4 on average).
        EXPECT_LT(maxDiff(viaMap, viaMatrix), 0.05) << "filter " << filter;
        EXPECT_LT(cv::norm(viaMap, viaMatrix, cv::NORM_L1) / (double)dsize.area(), 2e-3) << "filter " << filter;
    }
}

// For an affine map the corners and the edge extrapolation are exact: only
// float rounding of the map separates remap from warpAffine.
TEST(Remap, AffineMapMatchesWarpAffineUpToTheEdges) {
    const cv::Mat src = texture(cv::Size(200, 150));
    const cv::Matx23d toSource(2.6, -1.1, 30.0, 0.9, 2.2, -20.0);
    const cv::Size dsize(64, 48);
    const cv::Matx33d H(toSource(0, 0), toSource(0, 1), toSource(0, 2), toSource(1, 0), toSource(1, 1),
                        toSource(1, 2), 0, 0, 1);
    for (int filter : kFilters) {
        cv::Mat viaMap, viaMatrix;
        cv::mipwarp::remap(src, viaMap, mapOf(H, dsize), cv::noArray(), cv::INTER_CUBIC, cv::BORDER_CONSTANT,
                           cv::Scalar(0.5), withFilter(filter));
        cv::mipwarp::warpAffine(src, viaMatrix, toSource, dsize, cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                                cv::BORDER_CONSTANT, cv::Scalar(0.5), withFilter(filter));
        EXPECT_LT(maxDiff(viaMap, viaMatrix), 1e-3) << "filter " << filter;
    }
}

TEST(Remap, MapFormatsAgree) {
    const cv::Mat src = texture(cv::Size(120, 90));
    const cv::Matx33d toSource(1.7, 0.4, 3.3, -0.2, 1.9, 2.1, 0.001, 0.002, 1.0);
    const cv::Mat map = mapOf(toSource, cv::Size(70, 50));
    cv::Mat planes[2], fixed1, fixed2;
    cv::split(map, planes);
    cv::convertMaps(map, cv::noArray(), fixed1, fixed2, CV_16SC2);
    // The fixed-point pair holds the map rounded to 1/32 of a pixel.
    cv::Mat rounded(map.size(), CV_32FC2);
    for (int y = 0; y < map.rows; ++y)
        for (int x = 0; x < map.cols; ++x) {
            const cv::Vec2f p = map.at<cv::Vec2f>(y, x);
            rounded.at<cv::Vec2f>(y, x) = cv::Vec2f(cvRound(p[0] * 32) / 32.0f, cvRound(p[1] * 32) / 32.0f);
        }
    for (int filter : kFilters) {
        const WarpParams params = withFilter(filter);
        cv::Mat packed, separate, fixed, fixedRef;
        cv::mipwarp::remap(src, packed, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(), params);
        cv::mipwarp::remap(src, separate, planes[0], planes[1], cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(),
                           params);
        cv::mipwarp::remap(src, fixed, fixed1, fixed2, cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(), params);
        cv::mipwarp::remap(src, fixedRef, rounded, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(),
                           params);
        EXPECT_EQ(maxDiff(packed, separate), 0) << "filter " << filter;
        EXPECT_EQ(maxDiff(fixed, fixedRef), 0) << "filter " << filter;
        // Points moved by up to 1/64 of a pixel move the values of this
        // texture by its slope over 1/64 (below 0.01), except where a
        // footprint crosses the boundary between two pyramid levels.
        EXPECT_LT(cv::norm(fixed, packed, cv::NORM_L1) / (double)map.total(), 2e-3) << "filter " << filter;
        EXPECT_LT(maxDiff(fixed, packed), 0.05) << "filter " << filter;
    }
}

TEST(Remap, MipmapOverloadMatches) {
    const cv::Mat src = texture(cv::Size(96, 64));
    const cv::Mat map = mapOf(cv::Matx33d(2.5, 0.3, 1.0, 0.1, 2.0, 0.5, 0.0, 0.001, 1.0), cv::Size(40, 30));
    cv::Mat a, b;
    cv::mipwarp::remap(src, a, map, cv::noArray(), cv::INTER_LINEAR);
    cv::mipwarp::remap(cv::mipwarp::Mipmap(src), b, map, cv::noArray(), cv::INTER_LINEAR);
    EXPECT_EQ(maxDiff(a, b), 0);
}

TEST(Remap, TransparentBorderLeavesPixelsOutsideTheSourceUntouched) {
    const cv::Mat src = texture(cv::Size(40, 40));
    // A 2x shrink that maps the right half of the destination beyond the source.
    const cv::Mat map = mapOf(cv::Matx33d(2.0, 0, 0.5, 0, 2.0, 0.5, 0, 0, 1), cv::Size(40, 20));
    cv::Mat dst(map.size(), CV_32FC1, cv::Scalar(-1));
    cv::mipwarp::remap(src, dst, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
    EXPECT_EQ(maxDiff(dst(cv::Rect(20, 0, 20, 20)), cv::Mat(20, 20, CV_32FC1, cv::Scalar(-1))), 0);
    double lo = 0;
    cv::minMaxLoc(dst(cv::Rect(0, 0, 20, 20)), &lo);
    EXPECT_GE(lo, 0.0);
}

// A 3x shrink of a periodic texture, its x coordinate wrapped into the source
// so that the map has seams every few pixels: the one-sided differences at the
// seams are exact for this affine map, so under BORDER_WRAP it renders as the
// seamless map does. Not in the first and last columns, where a seam next to
// the map's edge leaves no side to take the x derivative from.
TEST(Remap, SeamsRenderAsTheSeamlessMap) {
    const cv::Mat src = texture(cv::Size(48, 48));
    const cv::Size dsize(60, 40);
    const cv::Mat seamless = mapOf(cv::Matx33d(3.0, 0.5, 0.25, -0.4, 2.5, 0.5, 0, 0, 1), dsize);
    cv::Mat seamed = seamless.clone();
    for (auto& p : cv::Mat_<cv::Vec2f>(seamed)) p[0] -= 48.0f * std::floor((p[0] + 0.5f) / 48.0f);
    for (int filter : kFilters) {
        cv::Mat a, b;
        cv::mipwarp::remap(src, a, seamless, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(),
                           withFilter(filter));
        cv::mipwarp::remap(src, b, seamed, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(),
                           withFilter(filter));
        const cv::Rect inner(1, 0, dsize.width - 2, dsize.height);
        EXPECT_LT(maxDiff(a(inner), b(inner)), 1e-4) << "filter " << filter;
    }
}

// Entries marked invalid (a point a million pixels away, as undistortion maps
// do, or NaN) give the border value, and their neighbours keep the footprints
// of the clean map, reconstructed from the other side.
TEST(Remap, InvalidEntriesGiveTheBorderAndSpareTheirNeighbours) {
    const cv::Mat src = texture(cv::Size(128, 128));
    const cv::Size dsize(50, 40);
    const cv::Mat clean = mapOf(cv::Matx33d(2.2, 0.3, 4.0, -0.2, 2.4, 6.0, 0, 0, 1), dsize);
    cv::Mat marked = clean.clone();
    const cv::Rect far(10, 8, 12, 9), isolated(35, 20, 1, 1), nan(40, 30, 3, 2);
    marked(far).setTo(cv::Scalar(-1e6, -1e6));
    marked(isolated).setTo(cv::Scalar(-1e6, -1e6));
    marked(nan).setTo(cv::Scalar(std::nan(""), std::nan("")));
    cv::Mat invalid(dsize, CV_8UC1, cv::Scalar(0));
    for (const cv::Rect& r : {far, isolated, nan}) invalid(r).setTo(255);
    for (int filter : kFilters) {
        cv::Mat a, b;
        cv::mipwarp::remap(src, a, clean, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0.75),
                           withFilter(filter));
        cv::mipwarp::remap(src, b, marked, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0.75),
                           withFilter(filter));
        EXPECT_TRUE(cv::checkRange(b)) << "filter " << filter;
        EXPECT_EQ(cv::norm(b, cv::Mat(dsize, CV_32FC1, cv::Scalar(0.75)), cv::NORM_INF, invalid), 0)
            << "filter " << filter;
        EXPECT_LT(cv::norm(a, b, cv::NORM_INF, ~invalid), 1e-4) << "filter " << filter;
    }
}

// Random maps, with jumps everywhere: finite output and no crash under every
// border mode.
TEST(Remap, RandomMapsGiveFiniteOutput) {
    const cv::Mat src = texture(cv::Size(64, 64));
    cv::Mat map(33, 47, CV_32FC2);
    cv::RNG rng(8);
    rng.fill(map, cv::RNG::UNIFORM, -200.0, 260.0);
    map.at<cv::Vec2f>(3, 4) = cv::Vec2f(1e30f, -1e30f);
    for (int border : {cv::BORDER_CONSTANT, cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101,
                       cv::BORDER_WRAP, cv::BORDER_TRANSPARENT})
        for (int filter : kFilters) {
            cv::Mat dst(map.size(), CV_32FC1, cv::Scalar(0));
            cv::mipwarp::remap(src, dst, map, cv::noArray(), cv::INTER_CUBIC, border, cv::Scalar(0.5),
                               withFilter(filter));
            EXPECT_TRUE(cv::checkRange(dst)) << "border " << border << " filter " << filter;
        }
}

} // namespace
