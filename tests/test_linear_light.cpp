// WarpParams::linearLight: the round trip through linear light is exact, and
// the warp averages light, not codes (issue 31's analytic facts).
#include "test_util.hpp"

using namespace mipwarp_test;
namespace mw = cv::mipwarp;

namespace {

//! IEC 61966-2-1's encode of a linear value in [0, 1], to a share of the maximum code.
double encodeShare(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055; }

mw::WarpParams inLinearLight(int filter = mw::FILTER_GAUSSIAN, bool linearLight = true) {
    mw::WarpParams p = withFilter(filter);
    p.linearLight = linearLight;
    return p;
}

//! Every code of `depth`, one a pixel, in a row of `cn` channels alike; alpha, where the image has it, `alpha`.
cv::Mat everyCode(int depth, int cn, int alpha) {
    const int n = depth == CV_8U ? 256 : 65536;
    cv::Mat codes(1, n, CV_32S);
    for (int v = 0; v < n; ++v) codes.at<int>(v) = v;
    codes.convertTo(codes, depth);
    std::vector<cv::Mat> planes(cn, codes);
    if (cn == 2 || cn == 4) planes.back() = cv::Mat(codes.size(), depth, cv::Scalar(alpha));
    cv::Mat image;
    cv::merge(planes, image);
    return image;
}

//! A checkerboard of one-texel squares, 0 and the depth's maximum.
cv::Mat checker(cv::Size size, int type) {
    const double white = CV_MAT_DEPTH(type) == CV_8U ? 255 : 65535;
    cv::Mat m(size, type, cv::Scalar::all(0));
    for (int y = 0; y < size.height; ++y)
        for (int x = (y & 1); x < size.width; x += 2) m.row(y).col(x).setTo(cv::Scalar::all(white));
    return m;
}

//! `colour` with an alpha channel of `alpha` after its channels.
cv::Mat withAlpha(const cv::Mat& colour, double alpha) {
    std::vector<cv::Mat> planes;
    cv::split(colour, planes);
    planes.push_back(cv::Mat(colour.size(), colour.depth(), cv::Scalar(alpha)));
    cv::Mat image;
    cv::merge(planes, image);
    return image;
}

//! The range of a CV_8U image's values.
std::pair<double, double> rangeOf(const cv::Mat& image) {
    double lo, hi;
    cv::minMaxLoc(image.reshape(1), &lo, &hi);
    return {lo, hi};
}

} // namespace

TEST(LinearLight, RoundTripIsExactForEveryCode) {
    // 8-bit without alpha through 16 bits of linear light, with alpha and
    // 16-bit through float: every code of every channel comes back.
    for (int depth : {CV_8U, CV_16U})
        for (int cn : {1, 3, 4}) {
            const int opaque = depth == CV_8U ? 255 : 65535;
            for (int alpha : {opaque, 1, 200}) {
                const cv::Mat codes = everyCode(depth, cn, alpha);
                cv::Mat linear, back;
                mw::toLinearLight(codes, linear);
                ASSERT_EQ(linear.type(), mw::linearLightType(codes.type()));
                mw::fromLinearLight(linear, back, codes.type());
                EXPECT_EQ(cv::norm(back, codes, cv::NORM_INF), 0)
                    << cv::typeToString(codes.type()) << " alpha " << alpha;
            }
        }
}

TEST(LinearLight, CodesDecodeAndEncodeByTheStandard) {
    // The decode of 8-bit codes in 16 bits, to rounding; the encode of every
    // 16-bit linear value to the nearest 8-bit code of the exact formula.
    cv::Mat linear, encoded;
    mw::toLinearLight(everyCode(CV_8U, 1, 0), linear);
    ASSERT_EQ(linear.type(), CV_16UC1);
    for (int v = 0; v < 256; ++v) {
        const double u = v / 255.0, l = u <= 0.04045 ? u / 12.92 : std::pow((u + 0.055) / 1.055, 2.4);
        EXPECT_NEAR(linear.at<ushort>(v), l * 65535, 0.5) << "code " << v;
    }
    EXPECT_EQ(linear.at<ushort>(128), 14146); // 0.2158 of white's light
    mw::fromLinearLight(everyCode(CV_16U, 1, 0), encoded, CV_8UC1);
    int off = 0;
    for (int l = 0; l < 65536; ++l) off += encoded.at<uchar>(l) != cvRound(255 * encodeShare(l / 65535.0));
    EXPECT_EQ(off, 0);
}

TEST(LinearLight, CheckerShrunkFourTimesIsHalfTheLight) {
    // Half the texels white: half of white's light is code 188 (0.7354 of
    // 255), where the mean of the codes is 128 (22% of the light).
    const cv::Size size(64, 64), dsize(16, 16);
    for (int filter : {mw::FILTER_GAUSSIAN, mw::FILTER_TRILINEAR, mw::FILTER_EWA, mw::FILTER_PREFILTER})
        for (int cn : {1, 3, 4}) {
            const cv::Mat src = cn == 4 ? withAlpha(checker(size, CV_8UC3), 255) : checker(size, CV_MAKETYPE(CV_8U, cn));
            for (const bool linearLight : {true, false}) {
                cv::Mat dst;
                mw::warpPerspective(src, dst, shrinkBy(4), dsize, cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(),
                                    inLinearLight(filter, linearLight));
                std::vector<cv::Mat> planes;
                cv::split(dst, planes);
                const double grey = linearLight ? 188 : 128;
                for (int c = 0; c < std::min(cn, 3); ++c) {
                    const auto [lo, hi] = rangeOf(planes[c]);
                    EXPECT_GE(lo, grey - 1) << "filter " << filter << " cn " << cn << " linear " << linearLight;
                    EXPECT_LE(hi, grey + 1) << "filter " << filter << " cn " << cn << " linear " << linearLight;
                }
                if (cn == 4) {
                    EXPECT_EQ(rangeOf(planes[3]), std::make_pair(255.0, 255.0));
                }
            }
        }
}

TEST(LinearLight, ConstantImageStaysExactlyConstant) {
    // A ground plane to the horizon, filtered, OpenCV's magnified part and
    // the texture's mean beyond the horizon: every pixel the same code.
    const cv::Size dsize(96, 64);
    const cv::Matx33d plane = groundPlane(dsize, 6, 20, 60);
    for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC3, CV_16UC4}) {
        const double scale = CV_MAT_DEPTH(type) == CV_8U ? 1 : 257;
        const cv::Scalar value = cv::Scalar(77, 140, 201, 180) * scale;
        const cv::Mat src(128, 128, type, value);
        for (int filter : kFilters) {
            cv::Mat dst;
            mw::warpPerspective(src, dst, plane, dsize, cv::INTER_LINEAR, cv::BORDER_REFLECT_101, cv::Scalar(),
                                inLinearLight(filter));
            EXPECT_EQ(cv::norm(dst, cv::Mat(dsize, type, value), cv::NORM_INF), 0)
                << cv::typeToString(type) << " filter " << filter;
        }
    }
}

TEST(LinearLight, IdentityReturnsTheSourceBitForBit) {
    for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4})
        for (int filter : kFilters) {
            cv::Mat src = randomImage(cv::Size(37, 23), type, 31);
            if (CV_MAT_CN(type) == 4) { // alpha 0 would clear the colour under it
                std::vector<cv::Mat> planes;
                cv::split(src, planes);
                cv::max(planes[3], 1, planes[3]);
                cv::merge(planes, src);
            }
            cv::Mat dst;
            mw::warpPerspective(src, dst, cv::Matx33d::eye(), cv::Size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                                cv::Scalar(), inLinearLight(filter));
            ASSERT_EQ(dst.type(), type);
            EXPECT_EQ(cv::norm(dst, src, cv::NORM_INF), 0) << cv::typeToString(type) << " filter " << filter;
        }
}

TEST(LinearLight, AlphaZeroGivesColourZeroAndNoFringe) {
    // An opaque red square on transparent green: the green under alpha 0
    // reaches no pixel, and a pixel of alpha 0 has colour 0.
    cv::Mat src(64, 64, CV_8UC4, cv::Scalar(0, 255, 0, 0));
    src(cv::Rect(16, 16, 32, 32)).setTo(cv::Scalar(0, 0, 255, 255));
    for (int filter : kFilters) {
        cv::Mat dst;
        mw::warpPerspective(src, dst, shrinkBy(3), cv::Size(21, 21), cv::INTER_LINEAR, cv::BORDER_REPLICATE,
                            cv::Scalar(), inLinearLight(filter));
        for (int y = 0; y < dst.rows; ++y)
            for (int x = 0; x < dst.cols; ++x) {
                const cv::Vec4b p = dst.at<cv::Vec4b>(y, x);
                EXPECT_EQ(p[1], 0) << "filter " << filter << " at " << x << "," << y;
                if (p[3] == 0) EXPECT_EQ(p, cv::Vec4b(0, 0, 0, 0)) << "filter " << filter << " at " << x << "," << y;
                else EXPECT_EQ(p[2], 255) << "filter " << filter << " at " << x << "," << y;
            }
    }
}

TEST(LinearLight, MipmapRemapAndBorderValueAgree) {
    // A pyramid's warp is the image's; remap with the same maps too; a
    // constant border of a code is that code.
    const cv::Mat src = checker(cv::Size(64, 64), CV_8UC3);
    const cv::Matx33d M = shrinkBy(4);
    cv::Mat fromImage, fromMipmap, remapped, mapX(16, 16, CV_32F), mapY(16, 16, CV_32F);
    mw::warpPerspective(src, fromImage, M, cv::Size(16, 16), cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(),
                        inLinearLight());
    mw::warpPerspective(mw::Mipmap(src), fromMipmap, M, cv::Size(16, 16), cv::INTER_LINEAR, cv::BORDER_WRAP,
                        cv::Scalar(), inLinearLight());
    EXPECT_EQ(cv::norm(fromImage, fromMipmap, cv::NORM_INF), 0);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) mapX.at<float>(y, x) = 4 * x + 1.5f, mapY.at<float>(y, x) = 4 * y + 1.5f;
    mw::remap(src, remapped, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_WRAP, cv::Scalar(), inLinearLight());
    EXPECT_LE(cv::norm(remapped, cv::Mat(16, 16, CV_8UC3, cv::Scalar::all(188)), cv::NORM_INF), 1);
    cv::Mat bordered;
    const cv::Scalar border(10, 128, 250);
    mw::warpPerspective(src, bordered, shrinkBy(4), cv::Size(32, 32), cv::INTER_LINEAR, cv::BORDER_CONSTANT, border,
                        inLinearLight());
    EXPECT_EQ(bordered.at<cv::Vec3b>(31, 31), cv::Vec3b(10, 128, 250));
}

TEST(LinearLight, TransparentBorderLeavesTheDestination) {
    const cv::Mat src = randomImage(cv::Size(32, 32), CV_8UC3, 5);
    cv::Mat dst = randomImage(cv::Size(48, 48), CV_8UC3, 6);
    const cv::Mat before = dst.clone();
    mw::warpPerspective(src, dst, shrinkBy(2), dst.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT, cv::Scalar(),
                        inLinearLight());
    EXPECT_EQ(cv::norm(dst(cv::Rect(16, 0, 32, 48)), before(cv::Rect(16, 0, 32, 48)), cv::NORM_INF), 0);
    EXPECT_GT(cv::norm(dst(cv::Rect(0, 0, 16, 16)), before(cv::Rect(0, 0, 16, 16)), cv::NORM_INF), 0);
}

TEST(LinearLight, RefusesImagesWithoutCodes) {
    for (int type : {CV_16SC1, CV_32FC3, CV_64FC1}) {
        const cv::Mat src(8, 8, type, cv::Scalar::all(0));
        cv::Mat dst;
        EXPECT_THROW(mw::warpPerspective(src, dst, shrinkBy(2), cv::Size(4, 4), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                                         cv::Scalar(), inLinearLight()),
                     cv::Exception);
        EXPECT_THROW(mw::toLinearLight(src, dst), cv::Exception);
    }
}
