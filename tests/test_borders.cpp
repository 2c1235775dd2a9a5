// Border modes by hand-computed cases, periodic tiling over many periods, and
// the line at infinity.
#include "test_util.hpp"

using namespace mipwarp_test;
namespace mw = cv::mipwarp;

namespace {
// dst(x) = src(x - 2) on the row [10 20 30 40]: dst 0 and 1 read src -2 and -1.
cv::Mat shiftedRow(int border, int filter, cv::Mat dst = cv::Mat()) {
    const cv::Mat src = (cv::Mat_<uchar>(1, 4) << 10, 20, 30, 40);
    mw::warpPerspective(src, dst, cv::Matx33d(1, 0, 2, 0, 1, 0, 0, 0, 1), cv::Size(4, 1), cv::INTER_LINEAR,
                        border, cv::Scalar(99), withFilter(filter));
    return dst;
}
cv::Matx33d kPerspectiveNoHorizon() { return cv::Matx33d(0.45, 0.08, 4, -0.05, 0.38, 6, 0.0009, 0.0012, 1); }
} // namespace

class BorderCase : public ::testing::TestWithParam<int> {};

TEST_P(BorderCase, EachModeExtrapolatesLikeOpenCV) {
    const int f = GetParam();
    const auto row = [](int a, int b) -> cv::Mat { return (cv::Mat_<uchar>(1, 4) << a, b, 10, 20); };
    EXPECT_EQ(maxDiff(shiftedRow(cv::BORDER_CONSTANT, f), row(99, 99)), 0);
    EXPECT_EQ(maxDiff(shiftedRow(cv::BORDER_REPLICATE, f), row(10, 10)), 0);
    EXPECT_EQ(maxDiff(shiftedRow(cv::BORDER_REFLECT, f), row(20, 10)), 0);
    EXPECT_EQ(maxDiff(shiftedRow(cv::BORDER_REFLECT_101, f), row(30, 20)), 0);
    EXPECT_EQ(maxDiff(shiftedRow(cv::BORDER_WRAP, f), row(30, 40)), 0);
    const cv::Mat untouched = (cv::Mat_<uchar>(1, 4) << 1, 2, 3, 4);
    EXPECT_EQ(maxDiff(shiftedRow(cv::BORDER_TRANSPARENT, f, untouched.clone()), row(1, 2)), 0);
}

TEST_P(BorderCase, EachModeAgreesWithCvWarpPerspectiveUnderTranslation) {
    // Integer translation: no interpolation weights, so OpenCV's own result is exact.
    const cv::Mat src = randomImage(cv::Size(9, 7), CV_8UC3);
    const cv::Matx33d shift(1, 0, -13, 0, 1, 11, 0, 0, 1);
    for (int border : {cv::BORDER_CONSTANT, cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101,
                       cv::BORDER_WRAP}) {
        cv::Mat ours, theirs;
        mw::warpPerspective(src, ours, shift, cv::Size(30, 30), cv::INTER_LINEAR, border, cv::Scalar(1, 2, 3),
                            withFilter(GetParam()));
        cv::warpPerspective(src, theirs, shift, cv::Size(30, 30), cv::INTER_LINEAR, border, cv::Scalar(1, 2, 3));
        EXPECT_EQ(maxDiff(ours, theirs), 0) << "border " << border;
    }
}

TEST_P(BorderCase, ConstantImageStaysConstantUnderAnyWarp) {
    const cv::Mat src(33, 47, CV_8UC3, cv::Scalar(17, 130, 250));
    const cv::Size dsize(64, 48);
    const cv::Matx33d warps[] = {
        shrinkBy(7.3), cv::Matx33d(3, 0.5, 1, -0.2, 2.5, 2, 0, 0, 1),
        groundPlane(dsize, 10, 15, 50), // horizon inside the image
        cv::Matx33d(0.01, 0.02, 30, 0.015, -0.01, 20, 0.0001, 0.00005, 1)};
    for (int border : {cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101, cv::BORDER_WRAP})
        for (const cv::Matx33d& M : warps) {
            cv::Mat dst;
            mw::warpPerspective(src, dst, M, dsize, cv::INTER_LINEAR, border, cv::Scalar(), withFilter(GetParam()));
            EXPECT_EQ(cv::norm(dst, cv::Mat(dsize, CV_8UC3, cv::Scalar(17, 130, 250)), cv::NORM_INF), 0)
                << "border " << border << " M " << M;
        }
}

TEST_P(BorderCase, WrapIsPeriodicOverManyPeriods) {
    const cv::Mat src = randomImage(cv::Size(16, 12), CV_32FC1);
    const mw::WarpParams p = withFilter(GetParam());
    cv::Mat near, far;
    const cv::Matx33d shrink = shrinkBy(1.7) * cv::Matx33d(1, 0.3, 0, 0, 1, 0, 0, 0, 1);
    mw::warpPerspective(src, near, shrink * cv::Matx33d(1, 0, -3, 0, 1, -5, 0, 0, 1), cv::Size(20, 20),
                        cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(), p);
    // 10^5 periods further along both axes.
    mw::warpPerspective(src, far, shrink * cv::Matx33d(1, 0, -3 - 16e5, 0, 1, -5 - 12e5, 0, 0, 1), cv::Size(20, 20),
                        cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(), p);
    EXPECT_LE(maxDiff(near, far), 1e-4);
}

TEST_P(BorderCase, FootprintCoveringManyPeriodsGivesTheMean) {
    const cv::Mat src = randomImage(cv::Size(16, 16), CV_32FC1);
    cv::Mat dst;
    mw::warpPerspective(src, dst, shrinkBy(160), cv::Size(8, 8), cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(),
                        withFilter(GetParam()));
    const double mean = cv::mean(src)[0];
    double lo, hi;
    cv::minMaxLoc(dst, &lo, &hi);
    EXPECT_NEAR(lo, mean, 0.02);
    EXPECT_NEAR(hi, mean, 0.02);
}

TEST_P(BorderCase, HalfOutsideFootprintMixesTheBorderValue) {
    // Footprint [-2.5, 1.5] x one row over a constant 100 with border 0: the
    // texels -2, -1 (outside) mirror 1, 0 (inside), so any symmetric weights give 50.
    const cv::Mat src(8, 8, CV_32FC1, cv::Scalar(100));
    const cv::Matx33d M(0.25, 0, 0.125, 0, 1, 0, 0, 0, 1); // x = (u + 0.5) / 4
    cv::Mat dst;
    mw::warpPerspective(src, dst, M, cv::Size(3, 3), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0),
                        withFilter(GetParam()));
    if (GetParam() == mw::FILTER_GAUSSIAN) {
        EXPECT_NEAR(dst.at<float>(1, 0), 50.f, 1e-4);
    }
    EXPECT_GT(dst.at<float>(1, 0), 25.f);
    EXPECT_LT(dst.at<float>(1, 0), 75.f);
    // Footprint [1.5, 5.5] x [0.5, 1.5]: all inside for the anisotropic filters;
    // trilinear reads a square of the long side and reaches the border above.
    if (GetParam() != mw::FILTER_TRILINEAR) {
        EXPECT_NEAR(dst.at<float>(1, 1), 100.f, 1e-4);
    }
}

TEST_P(BorderCase, BeyondTheHorizonGetsTheBorderTreatment) {
    const cv::Size dsize(40, 40);
    const cv::Matx33d M = groundPlane(dsize, 10, 10, 40); // horizon near row 12
    const cv::Mat src = randomImage(cv::Size(64, 64), CV_32FC1);
    const mw::WarpParams p = withFilter(GetParam());
    cv::Mat constant, wrap, transparent(dsize, CV_32FC1, cv::Scalar(-5));
    mw::warpPerspective(src, constant, M, dsize, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(3), p);
    mw::warpPerspective(src, wrap, M, dsize, cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(3), p);
    mw::warpPerspective(src, transparent, M, dsize, cv::INTER_LINEAR, cv::BORDER_TRANSPARENT, cv::Scalar(3), p);
    const double mean = cv::mean(src)[0];
    // Sky rows: nothing of the plane; ground rows near the bottom: the texture.
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < dsize.width; ++x) {
            EXPECT_EQ(constant.at<float>(y, x), 3.f);
            EXPECT_NEAR(wrap.at<float>(y, x), mean, 1e-5);
            EXPECT_EQ(transparent.at<float>(y, x), -5.f);
        }
    EXPECT_TRUE(cv::checkRange(constant) && cv::checkRange(wrap) && cv::checkRange(transparent));
    double lo, hi;
    cv::minMaxLoc(wrap, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
}

TEST_P(BorderCase, NegatedHomographyShowsTheSameSide) {
    // -M maps every point as M does. Without a horizon in the image, and with
    // the horizon in it but the whole source in front, both render alike.
    const cv::Mat src = randomImage(cv::Size(64, 64), CV_8UC1);
    const mw::WarpParams p = withFilter(GetParam());
    const cv::Size dsize(40, 40);
    for (const cv::Matx33d& M : {kPerspectiveNoHorizon(), groundPlane(dsize, 10, 10, 40)}) {
        cv::Mat plain, negated;
        mw::warpPerspective(src, plain, M, dsize, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(3), p);
        mw::warpPerspective(src, negated, -M, dsize, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(3), p);
        EXPECT_EQ(maxDiff(plain, negated), 0) << M;
        mw::warpPerspective(src, negated, (-M).inv(), dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                            cv::BORDER_CONSTANT, cv::Scalar(3), p);
        EXPECT_LE(maxDiff(plain, negated), 1) << M;
    }
}

TEST_P(BorderCase, NotANumberBorderValueStaysAtTheBorder) {
    // A float image's NaN border value ("no data") reaches only the pixels
    // whose footprint reads the border; the others are the warp with any
    // other border value, to the bit.
    const cv::Mat src = randomImage(cv::Size(64, 64), CV_32FC1);
    const mw::WarpParams p = withFilter(GetParam());
    const cv::Size dsize(40, 40);
    const cv::Matx33d M = groundPlane(dsize, 10, 10, 40);
    cv::Mat withNaN, withZero;
    mw::warpPerspective(src, withNaN, M, dsize, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(NAN), p);
    mw::warpPerspective(src, withZero, M, dsize, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0), p);
    int finite = 0;
    for (int y = 0; y < dsize.height; ++y)
        for (int x = 0; x < dsize.width; ++x) {
            const float a = withNaN.at<float>(y, x), b = withZero.at<float>(y, x);
            if (std::isnan(a)) continue;
            EXPECT_EQ(a, b) << "pixel " << x << ", " << y;
            ++finite;
        }
    EXPECT_GT(finite, dsize.area() / 5); // the ground below the horizon, away from the sides
}

INSTANTIATE_TEST_SUITE_P(Mipwarp, BorderCase, ::testing::ValuesIn(kFilters));
