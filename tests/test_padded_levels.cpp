// The levels padded by a call (padded_levels.hpp): each padded level is the
// level of the border-extended image, for odd and even sizes alike, and a
// warp under a mode that extends the image reads what it reads on the
// explicitly extended image.
#include "test_util.hpp"

#include "filter_setup.hpp"
#include "homography_footprints.hpp"
#include "kernel_builds.hpp"
#include "footprint_source.hpp"
#include "padded_levels.hpp"

#include <opencv2/imgproc.hpp>

using namespace mipwarp_test;
namespace mw = cv::mipwarp;

namespace {

const int kExtendingModes[] = {cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101, cv::BORDER_WRAP,
                               cv::BORDER_CONSTANT};

//! Level k of `image` extended under `mode` (cv::copyMakeBorder) by `margin`
//! texels of level k, made by the pyramid's 2x2 means k times: blocks of 2^k
//! x 2^k pixels aligned on the image's first, as in the pyramid, with margin
//! texels on each side and the level's partial last texels made whole.
cv::Mat levelOfExtended(const cv::Mat& image, int k, int margin, int mode, const cv::Scalar& value) {
    const int n = 1 << k;
    const cv::Size level((image.cols + n - 1) / n, (image.rows + n - 1) / n);
    cv::Mat extended;
    cv::copyMakeBorder(image, extended, margin * n, (level.height + margin) * n - image.rows, margin * n,
                       (level.width + margin) * n - image.cols, mode, value);
    for (int i = 0; i < k; ++i) cv::resize(extended, extended, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    return extended;
}

//! `image` extended by `pad` texels on every side under `mode`
//! (copyMakeBorder), and `toSource` moved onto it: the warp of it under
//! BORDER_CONSTANT that a warp of `image` under `mode` must equal.
struct ExtendedImage {
    cv::Mat image;
    cv::Matx33d toSource;
};
ExtendedImage extendedBy(const cv::Mat& image, int pad, int mode, const cv::Matx33d& toSource) {
    ExtendedImage e;
    cv::copyMakeBorder(image, e.image, pad, pad, pad, pad, mode);
    e.toSource = cv::Matx33d(1, 0, pad, 0, 1, pad, 0, 0, 1) * toSource;
    return e;
}

//! The padded level k with its margin, as one image.
cv::Mat withMargin(const mw::PaddedLevels& padded, int k) {
    const cv::Mat& inside = padded.level(k);
    const int m = padded.margin();
    const cv::Mat whole(inside.rows + 2 * m, inside.cols + 2 * m, inside.type(),
                        const_cast<uchar*>(inside.ptr(0)) - m * inside.step[0] - m * inside.elemSize(), inside.step[0]);
    return whole.clone();
}

} // namespace

// Odd and even widths and heights 1..9, every level, every mode that extends
// the image (and the constant border): the padded level, margin and partial
// last texels included, is the level of the explicitly extended image (the
// coarse levels' blocks span several periods of a thin axis: axisRuns takes
// them whole). Float
// texels, so that the means agree to float rounding (2x2 means chained
// against one mean in double: below 1e-6 of values in [0, 1)).
TEST(PaddedLevels, EachLevelIsTheLevelOfTheExtendedImage) {
    const int margin = 5;
    const cv::Scalar value(0.25);
    for (int width = 1; width <= 9; ++width)
        for (int height : {1, 2, 3, 4, 7}) {
            const cv::Mat image = randomImage(cv::Size(width, height), CV_32FC1, width * 16 + height);
            const mw::Mipmap pyramid(image);
            for (const int mode : kExtendingModes) {
                const mw::PaddedLevels padded(pyramid, pyramid.levels() - 1, margin, mode, value);
                for (int k = 0; k < pyramid.levels(); ++k) {
                    const cv::Mat expected = levelOfExtended(image, k, margin, mode, value);
                    EXPECT_LE(maxDiff(withMargin(padded, k), expected), 1e-6)
                        << "size " << width << "x" << height << " mode " << mode << " level " << k;
                }
            }
        }
}

// A 1-D ramp of odd width under BORDER_REFLECT: level 1's margin mirrors the
// image about its edge, so the texel past the partial last one, which covers
// pixels W + 1 and W + 2 (mirrored: W - 2 and W - 3), is their mean, and the
// partial texel itself covers W - 1 and its mirror W - 1.
TEST(PaddedLevels, ReflectOfAnOddRampAtLevelOne) {
    const cv::Mat ramp = (cv::Mat_<float>(1, 5) << 0, 1, 2, 3, 4);
    const mw::PaddedLevels padded(mw::Mipmap(ramp), 1, 2, cv::BORDER_REFLECT, cv::Scalar());
    const float* row = padded.level(1).ptr<float>(0);
    // Level-1 texels -2 .. 4 cover pixels -4..-3, -2..-1, 0..1, 2..3, 4..5, 6..7, 8..9,
    // mirrored: 3 2, 1 0, 0 1, 2 3, 4 4, 3 2, 1 0.
    const float expected[] = {2.5f, 0.5f, 0.5f, 2.5f, 4.0f, 2.5f, 0.5f};
    for (int i = -2; i <= 4; ++i) EXPECT_FLOAT_EQ(row[i], expected[i + 2]) << "texel " << i;
}

// A warp under a mode that extends the image reads, at every level, what it
// reads on the image extended by copyMakeBorder far enough that no footprint
// reaches the extended image's own edge (and by whole texels of the coarsest
// level read, so that both pyramids share their texels' blocks): odd and even
// sizes, the default filter and FILTER_TRILINEAR, shrinks that read levels
// 0 to 3 across the edges.
TEST(PaddedLevels, WarpEqualsTheWarpOfTheExtendedImage) {
    const int pad = 64;
    for (const cv::Size size : {cv::Size(45, 37), cv::Size(44, 36)})
        for (const int mode : {cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101, cv::BORDER_WRAP})
            for (const int filter : {mw::FILTER_GAUSSIAN, mw::FILTER_TRILINEAR})
                for (const double shrink : {1.5, 3.0, 7.0}) {
                    const cv::Mat image = randomImage(size, CV_32FC3, size.width + mode);
                    // Destination (x, y) reads (shrink x - 4, shrink y - 3) about; a few
                    // texels past each edge, inside the margin at every level.
                    const cv::Size dsize((int)((size.width + 8) / shrink), (int)((size.height + 6) / shrink));
                    const cv::Matx33d toSource(shrink, 0.2, -4, -0.15, shrink, -3, 0, 0, 1);
                    const ExtendedImage extended = extendedBy(image, pad, mode, toSource);
                    cv::Mat ours, theirs;
                    mw::warpPerspective(image, ours, toSource, dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, mode,
                                        cv::Scalar(), withFilter(filter));
                    mw::warpPerspective(extended.image, theirs, extended.toSource, dsize,
                                        cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(),
                                        withFilter(filter));
                    EXPECT_LE(maxDiff(ours, theirs), 1e-4)
                        << size << " mode " << mode << " filter " << filter << " shrink " << shrink;
                }
}

// A call reads the levels that its footprints' level of detail picks, and
// pads no more (KernelProbes::levelsRead, the count runWarp's texture holds):
// an affine map reads its one level (the area rule: the finest level holding
// at most 32 texels, so a shrink by 2^m reads level m - 2 from m = 3 on, and
// a rotation at 0.7 level 0), FILTER_TRILINEAR the two it blends (a shrink
// by 0.7: lambda 0.51, levels 0 and 1), and a homography the levels of the
// footprint that bounds its pixels' (largestFootprint): a mild perspective
// at 0.7 level 0 alone, a strong one that shrinks 6-20x level 2 at least,
// and one with its horizon in view every level.
TEST(PaddedLevels, ACallReadsTheLevelsItsFootprintsPick) {
    const mw::Mipmap pyramid(randomImage(cv::Size(256, 256), CV_8UC3));
    ASSERT_EQ(pyramid.levels(), 9);
    const auto levels = [&](const cv::Matx33d& toSource, int filter) {
        const mw::HomographyFootprints footprints(toSource, cv::Size(256, 256), cv::BORDER_REFLECT);
        // The best build this CPU runs (the first listed may not run here: AVX3).
        return mw::chooseKernels().probes->levelsRead(pyramid, footprints, cv::Size(180, 180),
                                                      mw::FilterSetup(withFilter(filter), cv::INTER_LINEAR));
    };
    const double c = std::cos(0.3) / 0.7, s = std::sin(0.3) / 0.7;
    const cv::Matx33d rotation(c, -s, 40, s, c, -20, 0, 0, 1);
    EXPECT_EQ(levels(rotation, mw::FILTER_GAUSSIAN), 1);
    EXPECT_EQ(levels(rotation, mw::FILTER_TRILINEAR), 2);
    for (int m = 3; m <= 6; ++m)
        EXPECT_EQ(levels(cv::Matx33d(1 << m, 0, 0, 0, 1 << m, 0, 0, 0, 1), mw::FILTER_GAUSSIAN), m - 1) << "shrink 2^" << m;
    const std::vector<cv::Point2f> corners = {{0, 0}, {255, 0}, {255, 255}, {0, 255}};
    const cv::Matx33d mild = cv::getPerspectiveTransform(
        std::vector<cv::Point2f>{{20, 10}, {170, 25}, {180, 175}, {5, 160}}, corners);
    EXPECT_EQ(levels(mild, mw::FILTER_GAUSSIAN), 1);
    EXPECT_EQ(levels(mild, mw::FILTER_EWA), 1);
    EXPECT_LE(levels(mild, mw::FILTER_TRILINEAR), 3); // lambda up to 1.05 at the bound
    const cv::Matx33d strong(6, 0.1, 0, 0, 6, 0, 0, -0.004, 1); // w from 1 down to 0.28
    EXPECT_GE(levels(strong, mw::FILTER_GAUSSIAN), 3);
    EXPECT_LT(levels(strong, mw::FILTER_GAUSSIAN), 9);
    EXPECT_EQ(levels(cv::Matx33d(1, 0.1, 0, 0, 1, 0, 0, -0.01, 1), mw::FILTER_GAUSSIAN), 9); // w = 0 at y = 100
}

// largestFootprint bounds every pixel's footprint: on random homographies
// in front of the camera (perspectives of 0-60% corner jitter, shrinks and
// rotations), each pixel's quad has bounding-box sides and area within the
// bound's square, and the bound is tight to within 4x on mild perspectives
// (so that it picks no level that the pixels do not read, or one more).
TEST(PaddedLevels, TheLargestFootprintBoundsEveryPixels) {
    cv::RNG rng(7);
    const std::vector<cv::Point2f> corners = {{0, 0}, {255, 0}, {255, 255}, {0, 255}};
    for (int trial = 0; trial < 60; ++trial) {
        const double jitter = trial < 30 ? 0.15 : 0.6, scale = rng.uniform(0.3, 1.5);
        std::vector<cv::Point2f> moved;
        for (const cv::Point2f& c : corners)
            moved.emplace_back((float)(scale * (c.x + 256 * jitter * rng.uniform(-0.5, 0.5))),
                               (float)(scale * (c.y + 256 * jitter * rng.uniform(-0.5, 0.5))));
        const cv::Matx33d toSource = cv::getPerspectiveTransform(moved, corners);
        const cv::Size dsize(rng.uniform(1, 300), rng.uniform(1, 300));
        const glm::dmat3 H = glm::transpose(glm::make_mat3(toSource.val));
        mw::Quad_<double> bound;
        if (!mw::largestFootprint(H, dsize, 1.0, bound)) continue; // a horizon in view
        const double side = bound.p[2].x - bound.p[0].x;
        const mw::HomographyFootprints footprints(toSource, cv::Size(256, 256), cv::BORDER_REFLECT);
        std::vector<mw::Quad_<double>> quads(dsize.width);
        std::vector<uchar> status(dsize.width);
        double largest = 0;
        for (int y = 0; y < dsize.height; ++y) {
            footprints.row(y, cv::Range(0, dsize.width), quads.data(), status.data());
            for (int x = 0; x < dsize.width; ++x) {
                if (status[x] != mw::FOOTPRINT_FILTER) continue;
                const mw::Quad_<double>& q = quads[x];
                double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL}, area = 0;
                for (int i = 0; i < 4; ++i) {
                    const glm::dvec2 &a = q.p[i], &b = q.p[(i + 1) % 4];
                    for (int axis = 0; axis < 2; ++axis)
                        lo[axis] = std::min(lo[axis], a[axis]), hi[axis] = std::max(hi[axis], a[axis]);
                    area += 0.5 * (a.x * b.y - b.x * a.y); // the shoelace
                }
                const double w = hi[0] - lo[0], h = hi[1] - lo[1];
                EXPECT_LE(std::max(w, h), side * (1 + 1e-9)) << "trial " << trial << " pixel " << x << ", " << y;
                EXPECT_LE(std::abs(area), side * side * (1 + 1e-9)) << "trial " << trial;
                largest = std::max({largest, w, h});
            }
        }
        if (jitter < 0.2 && largest > 0) {
            EXPECT_LE(side, 4 * largest) << "trial " << trial;
        }
    }
}

// A homography under a mode that extends the image pads level 0 as far as
// its destination reaches past the source, as an affine warp does: a mild
// perspective whose corners read up to 40 texels past the source equals the
// warp of the explicitly extended image within one 8-bit level, on at most
// 0.1% of the values (before, the pixels past the 20-texel margin took the
// exact filter).
TEST(PaddedLevels, AHomographyReadsFarPastTheEdgeFromItsMargin) {
    const int pad = 128;
    const cv::Size size(96, 80), dsize(100, 90);
    // The destination's corners to source points up to 40 texels past the source.
    const cv::Matx33d toSource = cv::getPerspectiveTransform(
        std::vector<cv::Point2f>{{0, 0}, {99, 0}, {99, 89}, {0, 89}},
        std::vector<cv::Point2f>{{-30, -20}, {120, -35}, {130, 110}, {-40, 100}});
    const glm::dmat3 map = glm::transpose(glm::make_mat3(toSource.val));
    EXPECT_GE(mw::levelMargin(&map, size, dsize, cv::BORDER_REFLECT, 0), mw::kLevelMargin + 35);
    for (const int mode : {cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101, cv::BORDER_WRAP}) {
        const cv::Mat image = randomImage(size, CV_8UC3, mode);
        const ExtendedImage extended = extendedBy(image, pad, mode, toSource);
        cv::Mat ours, theirs;
        mw::warpPerspective(image, ours, toSource, dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, mode);
        mw::warpPerspective(extended.image, theirs, extended.toSource, dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                            cv::BORDER_CONSTANT);
        EXPECT_LE(maxDiff(ours, theirs), 1) << "mode " << mode;
        // (The shifted matrix rounds a few footprints' float corners otherwise.)
        cv::Mat differs;
        cv::absdiff(ours.reshape(1), theirs.reshape(1), differs);
        EXPECT_LE(cv::countNonZero(differs), (int)differs.total() / 1000) << "mode " << mode;
    }
}

// An affine warp under a mode that extends the image pads its level as far
// as its destination reaches past the source (levelMargin), so that the
// tables shade a pixel far past the edge as one inside: an 8-bit rotation at
// a 2x shrink, whose corners read up to 40 texels past the source, equals the
// warp of the explicitly extended image to the bit (before, the pixels past
// the 20-texel margin took the exact filter, up to 2 levels away).
TEST(PaddedLevels, AnAffineWarpReadsFarPastTheEdgeFromItsMargin) {
    const int pad = 128;
    const cv::Size size(64, 48);
    const double c = 2 * std::cos(0.5), s = 2 * std::sin(0.5);
    const cv::Matx33d toSource(c, -s, 20, s, c, -30, 0, 0, 1);
    const glm::dmat3 map = glm::transpose(glm::make_mat3(toSource.val));
    EXPECT_GE(mw::levelMargin(&map, size, size, cv::BORDER_REFLECT, 0), mw::kLevelMargin + 40);
    EXPECT_EQ(mw::levelMargin(&map, size, size, cv::BORDER_CONSTANT, 0), mw::kLevelMargin);
    EXPECT_EQ(mw::levelMargin(nullptr, size, size, cv::BORDER_REFLECT, 0), mw::kLevelMargin);
    for (const int mode : {cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101, cv::BORDER_WRAP}) {
        const cv::Mat image = randomImage(size, CV_8UC3, mode);
        const ExtendedImage extended = extendedBy(image, pad, mode, toSource);
        cv::Mat ours, theirs;
        mw::warpAffine(image, ours, cv::Mat(toSource).rowRange(0, 2), size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                       mode);
        mw::warpAffine(extended.image, theirs, cv::Mat(extended.toSource).rowRange(0, 2), size,
                       cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT);
        EXPECT_EQ(maxDiff(ours, theirs), 0) << "mode " << mode;
    }
}

// The margin's reach is bounded by what the call holds (kPaddedShare): a
// 40000 x 1 source under a destination reaching 40000 texels past it (the
// fuzzer's: a padded copy of 10^10 texels) pads within 16 times the texels of
// source and destination, while a 2x shrink of a 256^2 image rotated by 45
// degrees about its centre, whose corners reach 234 texels past, pads all
// the way.
TEST(PaddedLevels, TheMarginStaysWithinTheCallsShare) {
    const auto paddedTexels = [](cv::Size size, int m) { return (size.width + 2.0 * m) * (size.height + 2.0 * m); };
    const cv::Size thin(40000, 1), square(256, 256);
    const glm::dmat3 far = glm::transpose(glm::make_mat3(cv::Matx33d(1, 0, -40000, 0, 1, 0, 0, 0, 1).val));
    const cv::Size dst(64, 64);
    const int m = mw::levelMargin(&far, thin, dst, cv::BORDER_REFLECT, 0);
    EXPECT_GE(m, mw::kLevelMargin);
    const double share = mw::kPaddedShare * (thin.area() + dst.area());
    EXPECT_LE(paddedTexels(thin, m), std::max(share, paddedTexels(thin, mw::kLevelMargin)));
    const double c = 2 * std::cos(CV_PI / 4), s = 2 * std::sin(CV_PI / 4);
    // Destination centre (127.5, 127.5) to source centre (127.5, 127.5).
    const cv::Matx33d rotation(c, -s, 127.5 - 127.5 * (c - s), s, c, 127.5 - 127.5 * (s + c), 0, 0, 1);
    const glm::dmat3 shrink = glm::transpose(glm::make_mat3(rotation.val));
    const double reach = 127.5 * 2 * std::sqrt(2.0) - 128; // a corner's distance past the edge
    EXPECT_GE(mw::levelMargin(&shrink, square, square, cv::BORDER_REFLECT, 0), mw::kLevelMargin + reach);
}
