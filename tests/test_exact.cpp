// Analytic identities that every filter must meet exactly or to rounding:
// identity, integer translation, inverse map, affine, aliasing, ROI, threads.
#include "test_util.hpp"

using namespace mipwarp_test;
namespace mw = cv::mipwarp;

namespace {

const int kDepths[] = {CV_8U, CV_16U, CV_32F, CV_64F};

// Every depth x channel count x filter.
class EveryType : public ::testing::TestWithParam<std::tuple<int, int, int>> {
protected:
    int type() const { return CV_MAKETYPE(std::get<0>(GetParam()), std::get<1>(GetParam())); }
    mw::WarpParams params() const { return withFilter(std::get<2>(GetParam())); }
};

} // namespace

TEST_P(EveryType, IdentityReturnsTheInput) {
    const cv::Mat src = randomImage(cv::Size(23, 17), type());
    cv::Mat dst;
    mw::warpPerspective(src, dst, cv::Matx33d::eye(), cv::Size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                        cv::Scalar(), params());
    ASSERT_EQ(dst.type(), src.type());
    ASSERT_EQ(dst.size(), src.size());
    EXPECT_EQ(maxDiff(dst, src), 0);
}

TEST_P(EveryType, IntegerTranslationIsExact) {
    const cv::Mat src = randomImage(cv::Size(20, 12), type());
    const cv::Matx33d shift(1, 0, 3, 0, 1, -2, 0, 0, 1); // dst(x, y) = src(x - 3, y + 2)
    cv::Mat dst;
    mw::warpPerspective(src, dst, shift, cv::Size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(),
                        params());
    EXPECT_EQ(maxDiff(dst(cv::Rect(3, 0, 17, 10)), src(cv::Rect(0, 2, 17, 10))), 0);
}

TEST_P(EveryType, ShrinkMatchesAcrossDepthsAndChannels) {
    // The same scene in every type agrees to rounding with its rendering in
    // another float depth: CV_64F for the others, CV_32F for CV_64F.
    const int depth = std::get<0>(GetParam()), cn = std::get<1>(GetParam());
    const cv::Mat src8 = randomImage(cv::Size(40, 40), CV_MAKETYPE(CV_8U, cn));
    cv::Mat src, srcF;
    const double scale = depth == CV_16U ? 257.0 : depth == CV_8U ? 1.0 : 1.0 / 255;
    src8.convertTo(src, depth, scale);
    src8.convertTo(srcF, depth == CV_64F ? CV_32F : CV_64F, scale);
    const cv::Matx33d M = shrinkBy(2.7) * cv::Matx33d(1, 0.2, 0, -0.1, 1, 3, 0.001, 0, 1);
    cv::Mat dst, ref;
    mw::warpPerspective(src, dst, M, cv::Size(14, 14), cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(),
                        params());
    mw::warpPerspective(srcF, ref, M, cv::Size(14, 14), cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(),
                        params());
    ref.convertTo(ref, dst.type());
    // Integer levels round at every pyramid step: allow a few steps of the depth.
    const double tol = depth == CV_8U ? 2.0 : depth == CV_16U ? 2 * 257.0 : 1e-5;
    EXPECT_LE(maxDiff(dst, ref), tol);
}

INSTANTIATE_TEST_SUITE_P(Mipwarp, EveryType,
                         ::testing::Combine(::testing::ValuesIn(kDepths), ::testing::Values(1, 2, 3, 4),
                                            ::testing::ValuesIn(kFilters)));

namespace {
// A perspective that shrinks and shears: every code path of the filters runs.
const cv::Matx33d kPerspective(0.45, 0.08, 4, -0.05, 0.38, 6, 0.0009, 0.0012, 1);
} // namespace

class EveryFilter : public ::testing::TestWithParam<int> {};

TEST_P(EveryFilter, InverseMapEqualsThePlainCall) {
    const cv::Mat src = randomImage(cv::Size(64, 48), CV_8UC3);
    cv::Mat plain, inverse;
    const mw::WarpParams p = withFilter(GetParam());
    mw::warpPerspective(src, plain, kPerspective, cv::Size(30, 24), cv::INTER_LINEAR, cv::BORDER_REFLECT_101,
                        cv::Scalar(), p);
    mw::warpPerspective(src, inverse, kPerspective.inv(), cv::Size(30, 24),
                        cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT_101, cv::Scalar(), p);
    // The two inverses differ in their last bits; a texel on a footprint's edge may flip.
    EXPECT_LE(maxDiff(plain, inverse), 1);
    EXPECT_LE(cv::norm(plain, inverse, cv::NORM_L1) / plain.total(), 0.01);
}

TEST_P(EveryFilter, AffineEqualsPerspectiveWithTheSameMatrix) {
    const cv::Mat src = randomImage(cv::Size(50, 40), CV_32FC1);
    const cv::Matx23d A(0.3, 0.1, 2, -0.1, 0.35, 5);
    const cv::Matx33d H(A(0, 0), A(0, 1), A(0, 2), A(1, 0), A(1, 1), A(1, 2), 0, 0, 1);
    cv::Mat affine, perspective;
    const mw::WarpParams p = withFilter(GetParam());
    mw::warpAffine(src, affine, A, cv::Size(20, 20), cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(), p);
    mw::warpPerspective(src, perspective, H, cv::Size(20, 20), cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(), p);
    EXPECT_EQ(maxDiff(affine, perspective), 0);
}

TEST_P(EveryFilter, DestinationMayBeTheSource) {
    const cv::Mat src = randomImage(cv::Size(40, 40), CV_8UC1);
    cv::Mat expected, inPlace = src.clone();
    const mw::WarpParams p = withFilter(GetParam());
    mw::warpPerspective(src, expected, kPerspective, cv::Size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                        cv::Scalar(7), p);
    mw::warpPerspective(inPlace, inPlace, kPerspective, cv::Size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                        cv::Scalar(7), p);
    EXPECT_EQ(maxDiff(inPlace, expected), 0);
}

TEST_P(EveryFilter, RoiSourceEqualsItsCopy) {
    const cv::Mat big = randomImage(cv::Size(80, 60), CV_8UC3);
    const cv::Mat roi = big(cv::Rect(7, 5, 50, 41));
    cv::Mat fromRoi, fromCopy;
    const mw::WarpParams p = withFilter(GetParam());
    for (int border : {cv::BORDER_CONSTANT, cv::BORDER_REFLECT, cv::BORDER_WRAP}) {
        mw::warpPerspective(roi, fromRoi, kPerspective, cv::Size(30, 30), cv::INTER_LINEAR, border, cv::Scalar(), p);
        mw::warpPerspective(roi.clone(), fromCopy, kPerspective, cv::Size(30, 30), cv::INTER_LINEAR, border,
                            cv::Scalar(), p);
        EXPECT_EQ(maxDiff(fromRoi, fromCopy), 0) << "border " << border;
    }
}

TEST_P(EveryFilter, OutputIsTheSameForAnyThreadCount) {
    const cv::Mat src = randomImage(cv::Size(256, 256), CV_8UC3);
    const cv::Size dsize(160, 120);
    const cv::Matx33d M = groundPlane(dsize, 40, 20, 100) * cv::Matx33d(1, 0, -128, 0, 1, -10, 0, 0, 1).inv();
    const mw::WarpParams p = withFilter(GetParam());
    const int saved = cv::getNumThreads();
    cv::Mat reference;
    cv::setNumThreads(1);
    mw::warpPerspective(src, reference, M, dsize, cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(), p);
    for (int threads : {2, 3, 8}) {
        cv::setNumThreads(threads);
        cv::Mat dst;
        mw::warpPerspective(src, dst, M, dsize, cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(), p);
        EXPECT_EQ(maxDiff(dst, reference), 0) << threads << " threads";
    }
    cv::setNumThreads(saved);
}

TEST_P(EveryFilter, PrebuiltMipmapEqualsTheImageCall) {
    const cv::Mat src = randomImage(cv::Size(64, 64), CV_16UC2);
    const mw::Mipmap pyr(src);
    cv::Mat a, b;
    const mw::WarpParams p = withFilter(GetParam());
    mw::warpPerspective(src, a, kPerspective, cv::Size(32, 32), cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(), p);
    mw::warpPerspective(pyr, b, kPerspective, cv::Size(32, 32), cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(), p);
    EXPECT_EQ(maxDiff(a, b), 0);
}

INSTANTIATE_TEST_SUITE_P(Mipwarp, EveryFilter, ::testing::ValuesIn(kFilters));
