// mipwarp against OpenCV's own cv::warpPerspective, cv::warpAffine and
// cv::remap (the OpenCV the library links, 4.6 on Debian 12) wherever
// filtering is not involved: INTER_NEAREST to the bit, magnification within
// OpenCV's 1/32-pixel coordinate grid, constants kept exactly, a singular M
// rendered as OpenCV renders it, and every type OpenCV takes. cv2 5.1 takes
// other arithmetic for some types; tests/python/test_cv2_parity.py holds the
// same facts against it, and docs/cv2_parity.md says where the two differ.
#include "test_util.hpp"

#include <cmath>

namespace mw = cv::mipwarp;
using mipwarp_test::maxDiff;
using mipwarp_test::kFilters;
using mipwarp_test::withFilter;

namespace {

const int kBorders[] = {cv::BORDER_CONSTANT,    cv::BORDER_REPLICATE, cv::BORDER_REFLECT,
                        cv::BORDER_REFLECT_101, cv::BORDER_WRAP,      cv::BORDER_TRANSPARENT};
const int kInterpolations[] = {cv::INTER_NEAREST, cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4,
                               cv::INTER_AREA};
const int kDepths[] = {CV_8U, CV_16U, CV_16S, CV_32F, CV_64F};
const int kChannels[] = {1, 3, 4, 6};
//! A `cn`-channel image of `depth` whose every element is `value` (cv::Mat's
//! Scalar constructor takes 4 channels at most).
cv::Mat filled(cv::Size size, int depth, int cn, double value) {
    cv::Mat m(size.height, size.width * cn, CV_MAKETYPE(depth, 1), cv::Scalar(value));
    return m.reshape(cn);
}

//! A value of `depth` that no rounding keeps by luck: not a power of two,
//! negative for CV_16S, not representable in fewer bits for the floats.
double oddValue(int depth) {
    switch (depth) {
    case CV_8U: return 173;
    case CV_16U: return 40009;
    case CV_16S: return -12345;
    case CV_32F: return 0.7;
    default: return 0.1 + 1.0 / 3.0;
    }
}

//! A scale about centre (c, c): the warps whose points fall on exact and
//! near halves of a texel, where the rounding of a tie shows.
cv::Matx33d scaleAbout(double s, double c) { return cv::Matx33d(s, 0, c * (1 - s), 0, s, c * (1 - s), 0, 0, 1); }

} // namespace

// ---------------------------------------------------------------------------
// A constant image with the border value equal to it stays exactly constant,
// in every depth, border mode, interpolation, channel count and filter, under
// magnification, a 1:1 rotation and minification (where the footprint is
// filtered: the mean of a constant is the constant). Exactly: the sums are
// taken relative to a texel of the image (weighted_sum-inl.h), so no rounding of the
// weights can move a constant, in any precision.
TEST(Cv2Parity, ConstantImageStaysExactlyConstant) {
    const cv::Size srcSize(23, 19), dsize(21, 17);
    const cv::Matx33d warps[] = {
        cv::Matx33d(2.7, 0.3, -4, -0.2, 2.4, -3, 0.002, 0.001, 1),                       // magnified
        cv::Matx33d(std::cos(0.5), -std::sin(0.5), 6, std::sin(0.5), std::cos(0.5), -4, 0, 0, 1), // 1:1 rotated
        cv::Matx33d(0.3, 0.05, 2, -0.04, 0.35, 1, 0.004, 0.002, 1),                       // minified
    };
    int warpsDone = 0;
    for (const int depth : kDepths)
        for (const int cn : kChannels) {
            const double value = oddValue(depth);
            const cv::Mat src = filled(srcSize, depth, cn, value);
            const cv::Mat expected = filled(dsize, depth, cn, value);
            for (const int border : kBorders)
                for (const int interpolation : kInterpolations)
                    for (const cv::Matx33d& M : warps)
                        for (const int filter : kFilters) {
                            cv::Mat dst = expected.clone(); // what BORDER_TRANSPARENT leaves
                            mw::warpPerspective(src, dst, M, dsize, interpolation, border, cv::Scalar::all(value),
                                                withFilter(filter));
                            ASSERT_EQ(cv::norm(dst.reshape(1), expected.reshape(1), cv::NORM_INF), 0)
                                << "depth " << depth << " cn " << cn << " border " << border << " interpolation "
                                << interpolation << " filter " << filter << " M " << M;
                            ++warpsDone;
                        }
        }
    EXPECT_EQ(warpsDone, 5 * 4 * 6 * 5 * 3 * 3);
}

// The float64 case: np.ones((512, 512)) rotated by 30 degrees at scale 1.
TEST(Cv2Parity, DoubleOnesRotatedStayOne) {
    const cv::Mat ones(512, 512, CV_64FC1, cv::Scalar(1.0));
    const cv::Mat R = cv::getRotationMatrix2D(cv::Point2f(255.5f, 255.5f), 30, 1.0);
    cv::Mat dst;
    mw::warpAffine(ones, dst, R, ones.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    EXPECT_EQ(cv::countNonZero(dst != 1.0), 0);
}

// CV_64F keeps double precision through the points and the weights: bilinear
// interpolation reproduces a linear ramp exactly, so a warp of one is the ramp
// at each pixel's point, to double rounding (a few ulps of values near 300:
// 1e-12 allowed), where float geometry misses by float's 1e-7 of the
// coordinates times the slope (3.4e-6 here on the float geometry before).
TEST(Cv2Parity, DoubleImagesKeepDoublePrecision) {
    const double a = 1.37, b = -0.61, c = 100.0;
    cv::Mat ramp(64, 80, CV_64FC1);
    for (int y = 0; y < ramp.rows; ++y)
        for (int x = 0; x < ramp.cols; ++x) ramp.at<double>(y, x) = a * x + b * y + c;
    const cv::Matx33d toSource(0.41, -0.23, 20.3, 0.19, 0.37, 15.7, 0.0011, -0.0007, 1); // magnifies 2-3x
    cv::Mat dst;
    mw::warpPerspective(ramp, dst, toSource, cv::Size(60, 50), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                        cv::BORDER_REPLICATE);
    double worst = 0;
    for (int y = 0; y < dst.rows; ++y)
        for (int x = 0; x < dst.cols; ++x) {
            const cv::Vec3d h = toSource * cv::Vec3d(x, y, 1);
            worst = std::max(worst, std::abs(dst.at<double>(y, x) - (a * h[0] / h[2] + b * h[1] / h[2] + c)));
        }
    EXPECT_LE(worst, 1e-12) << "worst error " << worst;
}

// ---------------------------------------------------------------------------
// Pure magnification (every footprint below a texel: plain interpolation)
// equals cv::warpPerspective within OpenCV's coordinate grid. OpenCV rounds
// each source point to 1/32 of a texel (INTER_BITS = 5), so its point lies
// within 1/64 of the true one along each axis and its value within
// (|dI/dx| + |dI/dy|) / 64 of the interpolant's at the true point, dI the
// interpolant's gradient. The image is smooth and vanishes on the border,
// I = c + a sin(pi (x + 1/2) / W) sin(2 pi (y + 1/2) / H), so that every border
// mode (BORDER_CONSTANT with the value c) extends it continuously and its
// gradient is at most G = a pi / W + 2 a pi / H texel^-1; the interpolants of
// such an image overshoot that by far less than twice, hence the bound
// 2 G / 64, plus a level for each side's rounding to an integer depth (OpenCV's
// 8-bit weights are 1/32768 fixed point, far below a level).
TEST(Cv2Parity, MagnificationMatchesOpenCVWithinItsCoordinateGrid) {
    const int W = 40, H = 32;
    const double c = 120, a = 100;
    const double G = a * CV_PI / W + 2 * a * CV_PI / H;
    const cv::Matx33d zoom(2.6, 0.25, 1.3, -0.2, 2.45, 0.6, 0.0006, 0.0004, 1);
    const cv::Size dsize(110, 90);
    double worstRatio = 0;
    for (const int depth : kDepths)
        for (const int cn : kChannels) {
            // The pattern in every channel, scaled into the depth's range.
            const double scale = depth == CV_16U ? 257.0 : depth == CV_16S ? -100.0 : depth >= CV_32F ? 1 / 255.0 : 1.0;
            cv::Mat plane(H, W, CV_64FC1);
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x)
                    plane.at<double>(y, x) = scale * (c + a * std::sin(CV_PI * (x + 0.5) / W) *
                                                              std::sin(2 * CV_PI * (y + 0.5) / H));
            std::vector<cv::Mat> planes(cn, plane);
            cv::Mat merged, src;
            cv::merge(planes, merged);
            merged.convertTo(src, depth);
            const bool integer = depth < CV_32F;
            const double tolerance = 2 * G * std::abs(scale) / 64 + (integer ? 1 : 0);
            for (const int border : {cv::BORDER_CONSTANT, cv::BORDER_REPLICATE, cv::BORDER_REFLECT,
                                     cv::BORDER_REFLECT_101, cv::BORDER_WRAP})
                for (const int interpolation : {cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4, cv::INTER_AREA}) {
                    // OpenCV takes only nearest and linear beyond 4 channels.
                    if (cn > 4 && (interpolation == cv::INTER_CUBIC || interpolation == cv::INTER_LANCZOS4)) continue;
                    cv::Mat ours, theirs;
                    const cv::Scalar borderValue = cv::Scalar::all(scale * c);
                    mw::warpPerspective(src, ours, zoom, dsize, interpolation, border, borderValue);
                    cv::warpPerspective(src, theirs, zoom, dsize, interpolation, border, borderValue);
                    const double d = maxDiff(ours.reshape(1), theirs.reshape(1));
                    EXPECT_LE(d, tolerance) << "depth " << depth << " cn " << cn << " border " << border
                                            << " interpolation " << interpolation;
                    worstRatio = std::max(worstRatio, d / tolerance);
                }
        }
    RecordProperty("worst_difference_over_tolerance", std::to_string(worstRatio));
}

// ---------------------------------------------------------------------------
// INTER_NEAREST is OpenCV's nearest-neighbour warp to the bit, ties included,
// never filtered: a label map stays a label map under any shrink. OpenCV 4.6
// and cv2 5.1 share their double-precision (warpPerspective) and fixed-point
// (warpAffine) point arithmetic for every type but 8U, 16U and 32F images of
// 1, 3 or 4 channels, which cv2 5.1 warps in float32: those are compared with
// cv2 in tests/python/test_cv2_parity.py, the others here.
namespace {

struct NearestCase {
    const char* label;
    cv::Matx33d M;
};

std::vector<NearestCase> nearestCases() {
    cv::RNG rng(7);
    std::vector<NearestCase> v = {
        {"scale 1.2 about 10", scaleAbout(1.2, 10)},
        {"scale 0.99 about 50", scaleAbout(0.99, 50)},
        {"scale 2 about 10", scaleAbout(2.0, 10)},
        {"scale 0.5 about 7", scaleAbout(0.5, 7)},
        {"half-pixel shift", cv::Matx33d(1, 0, 0.5, 0, 1, -2.5, 0, 0, 1)},
    };
    for (int i = 0; i < 4; ++i) {
        const double angle = rng.uniform(-3.0, 3.0), s = std::exp(rng.uniform(-1.0, 1.0));
        v.push_back({"rotation", cv::Matx33d(s * std::cos(angle), -s * std::sin(angle), rng.uniform(-20.0, 20.0),
                                             s * std::sin(angle), s * std::cos(angle), rng.uniform(-20.0, 20.0),
                                             rng.uniform(-0.003, 0.003), rng.uniform(-0.003, 0.003), 1)});
    }
    return v;
}

//! cv2 5.1 computes the points of these in float32, OpenCV 4.6 in double.
bool floatKernelType(int depth, int cn) {
    return (depth == CV_8U || depth == CV_16U || depth == CV_32F) && (cn == 1 || cn == 3 || cn == 4);
}

//! A label map: every element one of 0, 64, 128, 192.
cv::Mat labels(cv::Size size, int depth, int cn, uint64 seed) {
    cv::Mat m(size.height, size.width * cn, CV_32SC1);
    cv::RNG(seed).fill(m, cv::RNG::UNIFORM, 0, 4);
    cv::Mat out;
    m.convertTo(out, depth, 64);
    return out.reshape(cn);
}

} // namespace

TEST(Cv2Parity, NearestIsOpenCVsToTheBit) {
    const cv::Size srcSize(61, 47), dsize(70, 52);
    long pixels = 0;
    for (const NearestCase& k : nearestCases())
        for (const int depth : kDepths)
            for (const int cn : {1, 2, 3, 4, 6}) {
                // Those OpenCV 4.6 computes in double or in 1/1024 fixed point,
                // cv2 5.1 in float32: they differ where a point lies that close
                // to a half.
                if (floatKernelType(depth, cn)) continue;
                const cv::Mat src = labels(srcSize, depth, cn, 3);
                for (const int border : kBorders)
                    for (const int inverse : {0, (int)cv::WARP_INVERSE_MAP})
                        for (const bool affine : {false, true}) {
                            const int flags = cv::INTER_NEAREST | inverse;
                            cv::Mat ours = filled(dsize, depth, cn, 7), theirs = ours.clone();
                            const cv::Scalar bv(5, 6, 7, 8);
                            if (affine) {
                                const cv::Mat A = cv::Mat(k.M).rowRange(0, 2);
                                mw::warpAffine(src, ours, A, dsize, flags, border, bv);
                                cv::warpAffine(src, theirs, A, dsize, flags, border, bv);
                            } else {
                                mw::warpPerspective(src, ours, k.M, dsize, flags, border, bv);
                                cv::warpPerspective(src, theirs, k.M, dsize, flags, border, bv);
                            }
                            ASSERT_EQ(maxDiff(ours.reshape(1), theirs.reshape(1)), 0)
                                << k.label << " depth " << depth << " cn " << cn << " border " << border
                                << " inverse " << inverse << " affine " << affine;
                            pixels += ours.total();
                        }
            }
    EXPECT_GT(pixels, 1000000);
}

TEST(Cv2Parity, NearestRemapIsOpenCVsToTheBit) {
    // Points on quarter texels (so on exact halves too), a few far outside,
    // in each of cv::remap's map formats.
    const cv::Size srcSize(45, 37), mapSize(50, 30);
    cv::RNG rng(5);
    cv::Mat mapx(mapSize, CV_32FC1), mapy(mapSize, CV_32FC1);
    for (int y = 0; y < mapSize.height; ++y)
        for (int x = 0; x < mapSize.width; ++x) {
            mapx.at<float>(y, x) = rng.uniform(-200, 200) / 4.0f;
            mapy.at<float>(y, x) = rng.uniform(-200, 200) / 4.0f;
        }
    mapx.at<float>(0, 0) = 40000.5f; // saturates to 32767 in 16 bits
    mapy.at<float>(0, 1) = -1e6f;
    cv::Mat points, fixedAlone;
    cv::merge(std::vector<cv::Mat>{mapx, mapy}, points);
    cv::convertMaps(mapx, mapy, fixedAlone, cv::noArray(), CV_16SC2, true);
    // The fixed-point pair (CV_16SC2 with its CV_16UC1 index) is left to the
    // Python test: OpenCV 4.6 rounds its points up where the fraction is below
    // a half (its NNDeltaTab_i), cv2 5.1 and mipwarp where it is a half or more.
    const std::pair<cv::Mat, cv::Mat> maps[] = {{mapx, mapy}, {points, cv::Mat()}, {fixedAlone, cv::Mat()}};
    for (const int depth : kDepths)
        for (const int cn : {1, 2, 3, 4, 6}) {
            const cv::Mat src = labels(srcSize, depth, cn, 9);
            for (const int border : kBorders)
                for (const auto& map : maps) {
                    cv::Mat ours = filled(mapSize, depth, cn, 7), theirs = ours.clone();
                    mw::remap(src, ours, map.first, map.second, cv::INTER_NEAREST, border, cv::Scalar(5, 6, 7, 8));
                    cv::remap(src, theirs, map.first, map.second, cv::INTER_NEAREST, border, cv::Scalar(5, 6, 7, 8));
                    // OpenCV 4.6 saturates every point to 16 bits; so do cv2 5.1 and
                    // mipwarp, but for the float32 kernels' types, which keep 32.
                    if (floatKernelType(depth, cn) && map.first.type() != CV_16SC2)
                        ours(cv::Rect(0, 0, 2, 1)).copyTo(theirs(cv::Rect(0, 0, 2, 1)));
                    ASSERT_EQ(maxDiff(ours.reshape(1), theirs.reshape(1)), 0)
                        << "depth " << depth << " cn " << cn << " border " << border << " map "
                        << map.first.type();
                }
        }
}

TEST(Cv2Parity, NearestKeepsALabelMapALabelMap) {
    // Under every shrink and filter, INTER_NEAREST gives only source values.
    const cv::Mat src = labels(cv::Size(100, 100), CV_8U, 1, 11);
    for (const double s : {0.99, 0.5, 0.23, 0.05})
        for (const int filter : kFilters) {
            cv::Mat dst;
            mw::warpPerspective(src, dst, scaleAbout(s, 50) * cv::Matx33d(1, 0.1, 0, 0, 1, 0, 0.001, 0, 1),
                                cv::Size(100, 100), cv::INTER_NEAREST, cv::BORDER_REFLECT, cv::Scalar(), withFilter(filter));
            cv::Mat notLabel = (dst != 0) & (dst != 64) & (dst != 128) & (dst != 192);
            EXPECT_EQ(cv::countNonZero(notLabel), 0) << "scale " << s << " filter " << filter;
        }
}

// ---------------------------------------------------------------------------
// A singular or degenerate M is warped as OpenCV warps it: M inverted as
// OpenCV inverts it (cv::invert's LU for a homography, the 2x2 inverse for an
// affine map), a zero inverse where M is exactly singular. Nearest is compared
// to the bit (on CV_64F, whose points OpenCV 4.6 and cv2 5.1 compute alike);
// the other flags give finite output, the border value where every pixel lies
// at infinity, and OpenCV's value where the map collapses onto one point.
namespace {

cv::Matx33d gridElasticCell() {
    const cv::Point2f from[] = {{20, 0}, {30, 0}, {30, 10}, {20, 10}}, to[] = {{20, 0}, {30, 0}, {29, 16}, {29, 16}};
    return cv::Matx33d(cv::getPerspectiveTransform(from, to));
}

} // namespace

TEST(Cv2Parity, SingularMatrixIsWarpedAsOpenCVWarpsIt) {
    const cv::Mat src = mipwarp_test::randomImage(cv::Size(50, 40), CV_64FC3, 13);
    const cv::Size dsize(50, 40);
    const struct {
        const char* label;
        cv::Matx33d M;
    } cases[] = {
        {"zero", cv::Matx33d::zeros()},
        {"rank 1", cv::Matx33d(1, 1, 1, 1, 1, 1, 1, 1, 1)},
        {"rank 2", cv::Matx33d(1, 2, 3, 2, 4, 6, 0, 0, 1)},
        {"GridElasticDeform cell, det 9.5e-31", gridElasticCell()},
    };
    for (const auto& k : cases)
        for (const int inverse : {0, (int)cv::WARP_INVERSE_MAP})
            for (const int border : kBorders) {
                cv::Mat ours(dsize, CV_64FC3, cv::Scalar(7, 7, 7)), theirs = ours.clone();
                mw::warpPerspective(src, ours, k.M, dsize, cv::INTER_NEAREST | inverse, border, cv::Scalar::all(3));
                cv::warpPerspective(src, theirs, k.M, dsize, cv::INTER_NEAREST | inverse, border, cv::Scalar::all(3));
                EXPECT_EQ(maxDiff(ours, theirs), 0) << k.label << " inverse " << inverse << " border " << border;
                for (const int interpolation : {cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4})
                    for (const int filter : kFilters) {
                        mw::warpPerspective(src, ours, k.M, dsize, interpolation | inverse, border, cv::Scalar::all(3),
                                            withFilter(filter));
                        EXPECT_TRUE(cv::checkRange(ours)) << k.label << " interpolation " << interpolation;
                    }
            }
    // An exactly singular homography puts every pixel at infinity: the border
    // value, as cv2 5.1's float32 kernels give it (OpenCV 4.6 reads src(0, 0)).
    cv::Mat dst;
    mw::warpPerspective(src, dst, cv::Matx33d::zeros(), dsize, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(3));
    EXPECT_EQ(maxDiff(dst, cv::Mat(dsize, CV_64FC3, cv::Scalar::all(3))), 0);
    // Rank 1 under WARP_INVERSE_MAP sends every pixel to (1, 1) (with w = x +
    // y + 2, so that no footprint reaches the line at infinity, where mipwarp
    // puts the border).
    cv::Mat theirs;
    const cv::Matx33d rank1(1, 1, 2, 1, 1, 2, 1, 1, 2);
    mw::warpPerspective(src, dst, rank1, dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    cv::warpPerspective(src, theirs, rank1, dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    EXPECT_EQ(maxDiff(dst, theirs), 0);
    // A singular affine map sends every pixel to the origin, under any flag.
    for (const cv::Matx23d& A : {cv::Matx23d(1, 2, 0, 2, 4, 0), cv::Matx23d::zeros()})
        for (const int interpolation : {cv::INTER_NEAREST, cv::INTER_LINEAR, cv::INTER_CUBIC})
            for (const int border : {cv::BORDER_CONSTANT, cv::BORDER_REFLECT}) {
                mw::warpAffine(src, dst, A, dsize, interpolation, border);
                cv::warpAffine(src, theirs, A, dsize, interpolation, border);
                EXPECT_EQ(maxDiff(dst, theirs), 0) << A << " interpolation " << interpolation;
            }
}

TEST(Cv2Parity, NonFiniteMatrixStillThrows) {
    const cv::Mat src(8, 8, CV_8UC1, cv::Scalar(1));
    cv::Mat dst;
    EXPECT_THROW(mw::warpPerspective(src, dst, cv::Matx33d(1, 0, NAN, 0, 1, 0, 0, 0, 1), src.size()), cv::Exception);
    EXPECT_THROW(mw::warpAffine(src, dst, cv::Matx23d(1, 0, 0, 0, INFINITY, 0), src.size()), cv::Exception);
}

// ---------------------------------------------------------------------------
// What OpenCV takes, mipwarp takes: CV_16S, more than 4 channels,
// BORDER_ISOLATED (which a warp has no use for: it never reads outside the
// source, ROI or not); with OpenCV's results where nothing is filtered (an
// integer translation, whose points are exact), and the filtered results of
// many channels equal to each channel warped alone.
TEST(Cv2Parity, AcceptsWhatOpenCVAccepts) {
    const cv::Matx33d shift(1, 0, 3, 0, 1, -2, 0, 0, 1);
    const cv::Size dsize(30, 24);
    for (const int type : {CV_16SC1, CV_16SC3, CV_8UC(6), CV_16SC(5), CV_32FC(6), CV_64FC(8)}) {
        cv::Mat src(26, 28, type);
        cv::randu(src.reshape(1), -100, 200);
        for (const int border : {(int)cv::BORDER_CONSTANT, (int)cv::BORDER_REFLECT_101, (int)cv::BORDER_WRAP,
                                 cv::BORDER_REPLICATE | cv::BORDER_ISOLATED})
            for (const int interpolation : {cv::INTER_NEAREST, cv::INTER_LINEAR}) {
                cv::Mat ours, theirs;
                mw::warpPerspective(src, ours, shift, dsize, interpolation, border, cv::Scalar(1, 2, 3, 4));
                cv::warpPerspective(src, theirs, shift, dsize, interpolation, border & ~cv::BORDER_ISOLATED,
                                    cv::Scalar(1, 2, 3, 4));
                EXPECT_EQ(maxDiff(ours.reshape(1), theirs.reshape(1)), 0)
                    << cv::typeToString(type) << " border " << border << " interpolation " << interpolation;
                cv::Mat mapx(dsize, CV_32FC1), mapy(dsize, CV_32FC1);
                for (int y = 0; y < dsize.height; ++y)
                    for (int x = 0; x < dsize.width; ++x) mapx.at<float>(y, x) = x - 3.f, mapy.at<float>(y, x) = y + 2.f;
                mw::remap(src, ours, mapx, mapy, interpolation, border, cv::Scalar(1, 2, 3, 4));
                EXPECT_EQ(maxDiff(ours.reshape(1), theirs.reshape(1)), 0) << cv::typeToString(type) << " remap";
            }
        // Filtered: a many-channel warp is its channels warped one by one, to the bit.
        const mw::Mipmap pyramid(src);
        EXPECT_EQ(pyramid.type(), type);
        const cv::Matx33d shrink(0.31, 0.05, 2, -0.03, 0.28, 1, 0.002, 0.001, 1);
        for (const int filter : kFilters) {
            cv::Mat whole;
            mw::warpPerspective(pyramid, whole, shrink, dsize, cv::INTER_CUBIC, cv::BORDER_CONSTANT,
                                cv::Scalar(1, 2, 3, 4), withFilter(filter));
            std::vector<cv::Mat> planes;
            cv::split(src, planes);
            for (int c = 0; c < src.channels(); ++c) {
                cv::Mat alone, channel;
                mw::warpPerspective(planes[c], alone, shrink, dsize, cv::INTER_CUBIC, cv::BORDER_CONSTANT,
                                    cv::Scalar(cv::Scalar(1, 2, 3, 4)[c % 4]), withFilter(filter));
                cv::extractChannel(whole, channel, c);
                EXPECT_EQ(maxDiff(channel, alone), 0) << cv::typeToString(type) << " channel " << c
                                                      << " filter " << filter;
            }
        }
    }
}

TEST(Cv2Parity, ADsizeWithASideOfZeroOrLessIsTheSourceSize) {
    // cv::warpPerspective and cv::warpAffine take Size::empty() (a side <= 0) as src.size().
    cv::Mat src(20, 30, CV_8UC3);
    cv::randu(src, 0, 256);
    const cv::Matx33d shift(1, 0, 3, 0, 1, -2, 0, 0, 1);
    for (const cv::Size dsize : {cv::Size(0, 5), cv::Size(5, 0), cv::Size(-1, 5), cv::Size(5, -3)}) {
        cv::Mat ours, theirs;
        mw::warpPerspective(src, ours, shift, dsize);
        cv::warpPerspective(src, theirs, shift, dsize);
        EXPECT_EQ(ours.size(), src.size()) << dsize;
        EXPECT_EQ(maxDiff(ours, theirs), 0) << dsize;
        mw::warpAffine(src, ours, cv::Mat(shift).rowRange(0, 2), dsize);
        EXPECT_EQ(ours.size(), src.size()) << dsize;
    }
}
