// Reliability: every bad argument is rejected with a cv::Exception that names
// it; degenerate geometry (the horizon inside the image, footprints covering
// the texture a million times or almost nothing, folded quads, extreme
// anisotropy) gives finite output in the range of the inputs with bounded
// work; sides above 32767 work; one Mipmap shared by many threads gives the
// single-threaded result; the output does not depend on the thread count.
#include "test_util.hpp"

#include <climits>
#include <functional>
#include <limits>
#include <thread>

namespace mw = cv::mipwarp;
using mipwarp_test::maxDiff;
using mipwarp_test::randomImage;
using mipwarp_test::kFilters;
using mipwarp_test::withFilter;

namespace {

const int kBorders[] = {cv::BORDER_CONSTANT,    cv::BORDER_REPLICATE, cv::BORDER_REFLECT,
                        cv::BORDER_REFLECT_101, cv::BORDER_WRAP,      cv::BORDER_TRANSPARENT};
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// The bad-input matrix: each row is a call that must throw a cv::Exception
// whose message contains `names` (the argument at fault).

struct BadInput {
    const char* label;
    const char* names;
    std::function<void()> call;
};

std::ostream& operator<<(std::ostream& os, const BadInput& b) { return os << b.label; }

const cv::Mat kSrc = randomImage(cv::Size(16, 12), CV_8UC3);
const cv::Matx33d kEye = cv::Matx33d::eye();

std::function<void()> perspective(cv::InputArray src, cv::Mat M, cv::Size dsize = cv::Size(8, 8),
                                  int flags = cv::INTER_LINEAR, int border = cv::BORDER_CONSTANT,
                                  mw::WarpParams params = mw::WarpParams()) {
    const cv::Mat s = src.getMat();
    return [=] {
        cv::Mat dst;
        mw::warpPerspective(s, dst, M, dsize, flags, border, cv::Scalar(), params);
    };
}

std::function<void()> affine(cv::Mat M) {
    return [=] {
        cv::Mat dst;
        mw::warpAffine(kSrc, dst, M, cv::Size(8, 8));
    };
}

std::function<void()> remapWith(cv::Mat src, cv::Mat map1, cv::Mat map2 = cv::Mat(),
                                int interpolation = cv::INTER_LINEAR, int border = cv::BORDER_CONSTANT) {
    return [=] {
        cv::Mat dst;
        mw::remap(src, dst, map1, map2, interpolation, border);
    };
}

std::function<void()> withParams(void (*edit)(mw::WarpParams&)) {
    mw::WarpParams p;
    edit(p);
    return perspective(kSrc, cv::Mat(kEye), cv::Size(8, 8), cv::INTER_LINEAR, cv::BORDER_CONSTANT, p);
}

cv::Mat eyeWith(int r, int c, double v, int type = CV_64F) {
    cv::Mat m = cv::Mat::eye(3, 3, type);
    if (type == CV_32F) m.at<float>(r, c) = (float)v;
    else m.at<double>(r, c) = v;
    return m;
}

std::vector<BadInput> badInputs() {
    const cv::Mat eye(kEye);
    std::vector<BadInput> v = {
        {"EmptySource", "src", perspective(cv::Mat(), eye)},
        {"EmptySourceAffine", "src", [] { cv::Mat d; mw::warpAffine(cv::Mat(), d, cv::Matx23d(1, 0, 0, 0, 1, 0), cv::Size(4, 4)); }},
        {"EmptyMipmap", "Mipmap: src", [] { mw::Mipmap m{cv::Mat()}; }},
        {"Depth8S", "src", perspective(cv::Mat(4, 4, CV_8S, cv::Scalar(1)), eye)},
        {"Depth32S", "src", perspective(cv::Mat(4, 4, CV_32S, cv::Scalar(1)), eye)},
        {"Depth16F", "src", perspective(cv::Mat(4, 4, CV_16F, cv::Scalar(1)), eye)},
        {"MipmapDepth32S", "Mipmap: src", [] { mw::Mipmap m{cv::Mat(4, 4, CV_32S, cv::Scalar(1))}; }},
        {"ThreeDimensionalSource", "src", [] {
             const int sizes[] = {2, 3, 4};
             cv::Mat d;
             mw::warpPerspective(cv::Mat(3, sizes, CV_8U, cv::Scalar(0)), d, cv::Matx33d::eye(), cv::Size(4, 4));
         }},
        {"MipmapLevelNegative", "index", [] { mw::Mipmap(kSrc).level(-1); }},
        {"MipmapLevelPastTop", "index", [] { const mw::Mipmap m(kSrc); m.level(m.levels()); }},
        // 2^41 bytes: more than any machine here holds, and than AddressSanitizer serves.
        {"DsizeTooLargeToAllocate", "dsize", perspective(cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)), eye, cv::Size(1 << 20, 1 << 21))},
        // (2^31 - 1)^2 texels of 32 bytes: the byte count does not fit in size_t.
        {"DsizeBytesOverflow", "dsize", perspective(cv::Mat(4, 4, CV_64FC4, cv::Scalar(1)), eye, cv::Size(INT_MAX, INT_MAX))},
        {"MEmpty", "M", perspective(kSrc, cv::Mat())},
        {"MShape2x3", "M", perspective(kSrc, cv::Mat::eye(2, 3, CV_64F))},
        {"MShape4x4", "M", perspective(kSrc, cv::Mat::eye(4, 4, CV_64F))},
        {"MShape3x2", "M", perspective(kSrc, cv::Mat::eye(3, 2, CV_64F))},
        {"MShape1x9", "M", perspective(kSrc, cv::Mat(1, 9, CV_64F, cv::Scalar(1)))},
        {"MAffineShape3x3", "M", affine(cv::Mat::eye(3, 3, CV_64F))},
        {"MAffineShape2x2", "M", affine(cv::Mat::eye(2, 2, CV_64F))},
        {"MDtype32S", "M", perspective(kSrc, cv::Mat::eye(3, 3, CV_32S))},
        {"MDtype8U", "M", perspective(kSrc, cv::Mat::eye(3, 3, CV_8U))},
        {"MDtype16F", "M", perspective(kSrc, cv::Mat(3, 3, CV_16F, cv::Scalar(1)))},
        {"MTwoChannels", "M", perspective(kSrc, cv::Mat(3, 3, CV_64FC2, cv::Scalar(1)))},
        {"MNaN64F", "M", perspective(kSrc, eyeWith(0, 2, kNaN))},
        {"MNaN32F", "M", perspective(kSrc, eyeWith(2, 2, kNaN, CV_32F))},
        {"MPlusInf", "M", perspective(kSrc, eyeWith(1, 1, kInf))},
        {"MMinusInf32F", "M", perspective(kSrc, eyeWith(2, 0, -kInf, CV_32F))},
        {"MAffineNaN", "M", affine(cv::Mat(cv::Matx23d(1, 0, kNaN, 0, 1, 0)))},
        {"TexelsZero", "texels", withParams([](mw::WarpParams& p) { p.texels = 0; })},
        {"TexelsNegative", "texels", withParams([](mw::WarpParams& p) { p.texels = -5; })},
        {"TexelsAbove1024", "texels", withParams([](mw::WarpParams& p) { p.texels = 1025; })},
        {"TexelsIntMax", "texels", withParams([](mw::WarpParams& p) { p.texels = INT_MAX; })},
        {"AlphaNegative", "alpha", withParams([](mw::WarpParams& p) { p.alpha = -0.5f; })},
        {"AlphaAbove32", "alpha", withParams([](mw::WarpParams& p) { p.alpha = 32.5f; })},
        {"AlphaNaN", "alpha", withParams([](mw::WarpParams& p) { p.alpha = std::numeric_limits<float>::quiet_NaN(); })},
        {"AlphaInf", "alpha", withParams([](mw::WarpParams& p) { p.alpha = std::numeric_limits<float>::infinity(); })},
        {"FilterNegative", "filter", withParams([](mw::WarpParams& p) { p.filter = -1; })},
        {"FilterUnknown", "filter", withParams([](mw::WarpParams& p) { p.filter = 4; })},
        {"LodUnknown", "lod", withParams([](mw::WarpParams& p) { p.lod = 2; })},
        {"LodNegative", "lod", withParams([](mw::WarpParams& p) { p.lod = -1; })},
        {"BorderNegative", "borderMode", perspective(kSrc, eye, cv::Size(8, 8), cv::INTER_LINEAR, -1)},
        {"BorderSix", "borderMode", perspective(kSrc, eye, cv::Size(8, 8), cv::INTER_LINEAR, 6)},
        {"BorderSevenIsolated", "borderMode", perspective(kSrc, eye, cv::Size(8, 8), cv::INTER_LINEAR, 7 | cv::BORDER_ISOLATED)},
        {"FlagsInterMax", "flags", perspective(kSrc, eye, cv::Size(8, 8), cv::INTER_MAX)},
        {"FlagsUnknownBit", "flags", perspective(kSrc, eye, cv::Size(8, 8), cv::INTER_LINEAR | 32)},
        {"FlagsNegative", "flags", perspective(kSrc, eye, cv::Size(8, 8), -1)},
        {"FlagsPolar", "flags", perspective(kSrc, eye, cv::Size(8, 8), cv::INTER_LINEAR | cv::WARP_POLAR_LOG)},
        {"RemapEmptySource", "src", remapWith(cv::Mat(), cv::Mat(4, 4, CV_32FC2, cv::Scalar(1, 1)))},
        {"RemapEmptyMap1", "map1", remapWith(kSrc, cv::Mat())},
        {"RemapMap2SizeMismatch", "map2", remapWith(kSrc, cv::Mat(4, 4, CV_32FC1, cv::Scalar(1)), cv::Mat(4, 5, CV_32FC1, cv::Scalar(1)))},
        {"RemapMapType64F", "maps", remapWith(kSrc, cv::Mat(4, 4, CV_64FC2, cv::Scalar(1, 1)))},
        {"RemapMap1AloneOneChannel", "maps", remapWith(kSrc, cv::Mat(4, 4, CV_32FC1, cv::Scalar(1)))},
        {"RemapMapPair32FC2With32FC1", "maps", remapWith(kSrc, cv::Mat(4, 4, CV_32FC2, cv::Scalar(1, 1)), cv::Mat(4, 4, CV_32FC1, cv::Scalar(1)))},
        {"RemapMapPair16SC2With32FC1", "unsupported maps CV_16SC2 and CV_32FC1", remapWith(kSrc, cv::Mat(4, 4, CV_16SC2, cv::Scalar(1, 1)), cv::Mat(4, 4, CV_32FC1, cv::Scalar(1)))},
        {"RemapInterpolationWarpFlag", "interpolation", remapWith(kSrc, cv::Mat(4, 4, CV_32FC2, cv::Scalar(1, 1)), cv::Mat(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP)},
        {"RemapInterpolationMax", "interpolation", remapWith(kSrc, cv::Mat(4, 4, CV_32FC2, cv::Scalar(1, 1)), cv::Mat(), cv::INTER_MAX)},
        {"RemapInterpolationUnknownBit", "interpolation must be an INTER_* value", remapWith(kSrc, cv::Mat(4, 4, CV_32FC2, cv::Scalar(1, 1)), cv::Mat(), 9)},
        {"RemapBorder", "borderMode", remapWith(kSrc, cv::Mat(4, 4, CV_32FC2, cv::Scalar(1, 1)), cv::Mat(), cv::INTER_LINEAR, 9)},
        {"RemapTexels", "texels", [] {
             cv::Mat d;
             mw::WarpParams p;
             p.texels = 2000;
             mw::remap(kSrc, d, cv::Mat(4, 4, CV_32FC2, cv::Scalar(1, 1)), cv::noArray(), cv::INTER_LINEAR,
                       cv::BORDER_CONSTANT, cv::Scalar(), p);
         }},
        {"RemapDstIsMap", "dst", [] {
             cv::Mat map(4, 4, CV_32FC2, cv::Scalar(1, 1));
             mw::remap(kSrc, map, map, cv::noArray(), cv::INTER_LINEAR);
         }},
        {"MipmapOverloadBadM", "M", [] { cv::Mat d; mw::warpPerspective(mw::Mipmap(kSrc), d, eyeWith(1, 2, kNaN), cv::Size(4, 4)); }},
        {"MipmapOverloadBadTexels", "texels", [] {
             cv::Mat d;
             mw::WarpParams p;
             p.texels = 0;
             mw::warpPerspective(mw::Mipmap(kSrc), d, cv::Matx33d::eye(), cv::Size(4, 4), cv::INTER_LINEAR,
                                 cv::BORDER_CONSTANT, cv::Scalar(), p);
         }},
    };
    return v;
}

class BadInputMatrix : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputMatrix, ThrowsAndNamesTheArgument) {
    const BadInput& b = GetParam();
    try {
        b.call();
        ADD_FAILURE() << b.label << ": no exception";
    } catch (const cv::Exception& e) {
        EXPECT_NE(std::string(e.what()).find(b.names), std::string::npos)
            << b.label << ": the message does not name '" << b.names << "':\n" << e.what();
    }
}

INSTANTIATE_TEST_SUITE_P(Reliability, BadInputMatrix, ::testing::ValuesIn(badInputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.label); });

// ---------------------------------------------------------------------------
// Degenerate geometry. With INTER_LINEAR every filter takes a convex
// combination of texels and the border value, so a float output must be
// finite and inside [min, max] of the source and the border value.

struct Range1 {
    double lo, hi;
};

void expectFiniteWithin(const cv::Mat& dst, Range1 r, const std::string& what) {
    ASSERT_TRUE(cv::checkRange(dst, true, nullptr, r.lo - 1e-3, r.hi + 1e-3)) << what;
}

// Warps a CV_32FC1 source through `M` (destination to source) with every
// filter and border mode and checks the output range.
void expectDefinedEverywhere(const cv::Matx33d& toSource, cv::Size dsize, const std::string& what) {
    const cv::Mat src = randomImage(cv::Size(37, 23), CV_32FC1);
    const mw::Mipmap pyramid(src);
    const double border = 300.0; // outside the source's range, so a stray weight shows
    for (int filter : kFilters)
        for (int mode : kBorders) {
            cv::Mat dst(dsize, CV_32FC1, cv::Scalar(border)); // BORDER_TRANSPARENT keeps it
            mw::warpPerspective(pyramid, dst, toSource, dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, mode,
                                cv::Scalar::all(border), withFilter(filter));
            expectFiniteWithin(dst, {0, border},
                               what + " filter " + std::to_string(filter) + " border " + std::to_string(mode));
        }
}

TEST(ReliabilityGeometry, HorizonInsideTheImage) {
    // w = 0.02 y - 0.5 + ... crosses the destination at row 25 of 64.
    expectDefinedEverywhere(cv::Matx33d(1, 0.3, -5, 0, 1, -3, 0.0, 0.04, -1.0), cv::Size(48, 64), "horizon");
    // A tilted horizon through the middle, the sky side above.
    expectDefinedEverywhere(cv::Matx33d(0.5, 0.1, 0, 0.05, 0.5, 0, 0.01, 0.02, -0.6), cv::Size(64, 48),
                            "tilted horizon");
}

TEST(ReliabilityGeometry, CornerBehindTheCamera) {
    // w = y - 9.75: row 10 has its centre in front (w = 0.25) and its top
    // corners behind (w = -0.25), so its quads fold over the line at infinity.
    expectDefinedEverywhere(cv::Matx33d(1, 0, 0, 0, 1, 0, 0, 1, -9.75), cv::Size(32, 24), "fold");
    // The same fold along a column, and one through a single pixel corner.
    expectDefinedEverywhere(cv::Matx33d(1, 0, 0, 0, 1, 0, 1, 0, -7.75), cv::Size(24, 16), "fold column");
    expectDefinedEverywhere(cv::Matx33d(1, 0, 0, 0, 1, 0, 1, 1, -10.0), cv::Size(16, 16), "fold corner");
}

TEST(ReliabilityGeometry, ExtremeAnisotropy) {
    expectDefinedEverywhere(cv::Matx33d(1e4, 0, 0, 0, 1e-4, 5, 0, 0, 1), cv::Size(16, 16), "1e8:1");
    expectDefinedEverywhere(cv::Matx33d(3e3, 3e3, 0, -1e-3, 1e-3, 7, 0, 0, 1), cv::Size(16, 16), "diagonal");
}

TEST(ReliabilityGeometry, AlmostZeroArea) {
    expectDefinedEverywhere(cv::Matx33d(1e-6, 0, 9.5, 0, 1e-6, 4.25, 0, 0, 1), cv::Size(16, 16), "1e-12 texel^2");
    // Every footprint is a speck at (9.5, 4.25): the bilinear value there.
    const cv::Mat src = randomImage(cv::Size(37, 23), CV_32FC1);
    cv::Mat dst;
    mw::warpPerspective(src, dst, cv::Matx33d(1e-6, 0, 9.5, 0, 1e-6, 4.25, 0, 0, 1), cv::Size(4, 4),
                        cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    const float expected = 0.75f * (0.5f * src.at<float>(4, 9) + 0.5f * src.at<float>(4, 10)) +
                           0.25f * (0.5f * src.at<float>(5, 9) + 0.5f * src.at<float>(5, 10));
    EXPECT_LE(maxDiff(dst, cv::Mat(dst.size(), CV_32F, cv::Scalar(expected))), 1e-3);
}

// Maps holding NaN, Inf, far points, points behind one another and a fold:
// remap's footprints come from neighbouring entries, so every kind of
// neighbour must give a defined pixel.
TEST(ReliabilityGeometry, RemapWithDegenerateMaps) {
    const cv::Mat src = randomImage(cv::Size(37, 23), CV_32FC1);
    const float kSpecial[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(), 1e30f, -1e30f, 4e6f, 0.0f};
    cv::Mat map(24, 32, CV_32FC2);
    cv::RNG rng(5);
    for (int y = 0; y < map.rows; ++y)
        for (int x = 0; x < map.cols; ++x) {
            cv::Vec2f& p = map.at<cv::Vec2f>(y, x);
            // A smooth shrink folded back on itself at x = 16, with special entries sprinkled in.
            p = cv::Vec2f(1.5f * (x < 16 ? x : 32 - x), 0.9f * y);
            if (rng.uniform(0, 5) == 0) p[rng.uniform(0, 2)] = kSpecial[rng.uniform(0, 7)];
        }
    const double border = 300.0;
    for (int filter : kFilters)
        for (int mode : kBorders) {
            cv::Mat dst(map.size(), CV_32FC1, cv::Scalar(border));
            mw::remap(src, dst, map, cv::noArray(), cv::INTER_LINEAR, mode, cv::Scalar::all(border),
                      withFilter(filter));
            expectFiniteWithin(dst, {0, border}, "remap filter " + std::to_string(filter) + " border " +
                                                     std::to_string(mode));
        }
}

// remap's maps through the horizon (the homography of the fuzzer's slow input,
// whose saved form is tests/fuzz/seeds/slow-remap-quad): footprints thousands
// of texels long from neighbouring entries on both sides of the line at
// infinity, at the largest texel budget.
TEST(ReliabilityGeometry, RemapThroughTheHorizon) {
    const cv::Matx33d H(-0.193074587388431, 0.1890342263660946, 3349.108695983887, -5.242579699354995e-09,
                        -0.0003354626278615466, 10000, -0.1999968560473018, 0.2000030778735398, 1);
    cv::Mat map(64, 64, CV_32FC2);
    for (int y = 0; y < map.rows; ++y)
        for (int x = 0; x < map.cols; ++x) {
            const cv::Vec3d h = H * cv::Vec3d(x, y, 1);
            map.at<cv::Vec2f>(y, x) = cv::Vec2f((float)(h[0] / h[2]), (float)(h[1] / h[2]));
        }
    const cv::Mat src = randomImage(cv::Size(55, 37), CV_32FC2);
    mw::WarpParams p;
    p.texels = 1024;
    for (int mode : kBorders) {
        cv::Mat dst(map.size(), src.type(), cv::Scalar::all(0.5));
        mw::remap(src, dst, map, cv::noArray(), cv::INTER_LINEAR, mode, cv::Scalar::all(0.5), p);
        expectFiniteWithin(dst, {0, 1}, "border " + std::to_string(mode));
    }
}

// A 64x64 destination whose every footprint covers the 64x64 texture about a
// million times (64000 texels a side): the filters must read a bounded number
// of texels per pixel (this test would run for minutes otherwise) and, under
// BORDER_WRAP, return the texture's mean.
TEST(ReliabilityGeometry, FootprintCoversTheTextureAMillionTimes) {
    const cv::Mat src = randomImage(cv::Size(64, 64), CV_32FC1);
    const double mean = cv::mean(src)[0];
    const cv::Matx33d toSource(64000, 0, 0, 0, 64000, 0, 0, 0, 1);
    for (int filter : kFilters)
        for (int texels : {1, 32, 1024}) {
            mw::WarpParams p = withFilter(filter);
            p.texels = texels;
            cv::Mat dst;
            mw::warpPerspective(src, dst, toSource, cv::Size(64, 64), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                                cv::BORDER_WRAP, cv::Scalar(), p);
            EXPECT_LE(maxDiff(dst, cv::Mat(dst.size(), CV_32F, cv::Scalar(mean))), 1e-2)
                << "filter " << filter << " texels " << texels;
        }
}

// ---------------------------------------------------------------------------
// Tiny and long textures.

TEST(ReliabilityTextures, OneByOneIsConstant) {
    const cv::Mat src(1, 1, CV_32FC3, cv::Scalar(7, 8, 9));
    for (int filter : kFilters)
        for (int mode : {cv::BORDER_REPLICATE, cv::BORDER_REFLECT, cv::BORDER_REFLECT_101, cv::BORDER_WRAP})
            for (const cv::Matx33d& M : {cv::Matx33d(40, 0, 0, 0, 40, 0, 0, 0, 1),       // magnify
                                         cv::Matx33d(0.01, 0, 0, 0, 0.01, 0, 0, 0, 1),   // minify
                                         cv::Matx33d(1, 0.2, 3, 0.1, 1, -2, 0.01, 0.02, 1)}) {
                cv::Mat dst;
                mw::warpPerspective(src, dst, M, cv::Size(9, 5), cv::INTER_LINEAR, mode, cv::Scalar(), withFilter(filter));
                EXPECT_LE(maxDiff(dst, cv::Mat(dst.size(), dst.type(), cv::Scalar(7, 8, 9))), 1e-4)
                    << "filter " << filter << " border " << mode;
            }
}

TEST(ReliabilityTextures, OneByNAndNByOne) {
    for (const cv::Size size : {cv::Size(1, 17), cv::Size(17, 1), cv::Size(2, 1), cv::Size(1, 2)}) {
        const cv::Mat src = randomImage(size, CV_8UC1);
        const mw::Mipmap pyramid(src);
        EXPECT_EQ(pyramid.level(pyramid.levels() - 1).size(), cv::Size(1, 1));
        for (int filter : kFilters) {
            cv::Mat dst;
            mw::warpPerspective(pyramid, dst, cv::Matx33d::eye(), size, cv::INTER_LINEAR, cv::BORDER_REPLICATE,
                                cv::Scalar(), withFilter(filter));
            EXPECT_EQ(maxDiff(src, dst), 0) << size << " filter " << filter;
            mw::warpPerspective(pyramid, dst, cv::Matx33d(0.25, 0.1, 0, 0.05, 0.25, 0, 0.001, 0.002, 1),
                                cv::Size(33, 21), cv::INTER_LINEAR, cv::BORDER_REFLECT, cv::Scalar(),
                                withFilter(filter));
            double lo, hi, srcLo, srcHi;
            cv::minMaxLoc(dst, &lo, &hi);
            cv::minMaxLoc(src, &srcLo, &srcHi);
            EXPECT_GE(lo, srcLo);
            EXPECT_LE(hi, srcHi);
        }
    }
}

// cv::remap stores coordinates as shorts and stops at 32767; the footprint
// filter has no such limit. A ramp f(x) = x halves to f(x) = 2x.
TEST(ReliabilityTextures, SidesAbove32767) {
    for (const bool vertical : {false, true}) {
        const int n = 40000;
        cv::Mat ramp(1, n, CV_32FC1);
        for (int i = 0; i < n; ++i) ramp.at<float>(0, i) = (float)i;
        if (vertical) ramp = ramp.t();
        const cv::Size full = ramp.size(), half = vertical ? cv::Size(1, n / 2) : cv::Size(n / 2, 1);
        for (int filter : kFilters) {
            cv::Mat dst;
            mw::warpPerspective(ramp, dst, cv::Matx33d::eye(), cv::Size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE,
                                cv::Scalar(), withFilter(filter));
            EXPECT_EQ(maxDiff(ramp, dst), 0) << "identity, filter " << filter;
            mw::warpPerspective(ramp, dst, cv::Matx33d(0.5, 0, 0, 0, 0.5, 0, 0, 0, 1), half, cv::INTER_LINEAR,
                                cv::BORDER_REPLICATE, cv::Scalar(), withFilter(filter));
            cv::Mat expected(half, CV_32FC1);
            for (int i = 0; i < n / 2; ++i) expected.at<float>(vertical ? i : 0, vertical ? 0 : i) = 2.0f * i;
            // The first and last pixels see the replicated edge.
            const cv::Rect inner = vertical ? cv::Rect(0, 2, 1, n / 2 - 4) : cv::Rect(2, 0, n / 2 - 4, 1);
            // Float coordinates near 40000 are 1/256 apart, which tilts the weights a little.
            EXPECT_LE(maxDiff(dst(inner), expected(inner)), 0.125) << "halving, filter " << filter;
            // And a destination above 32767 from a small source.
            mw::warpPerspective(cv::Mat(3, 2, CV_32FC1, cv::Scalar(5)), dst, cv::Matx33d::eye(), full,
                                cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(), withFilter(filter));
            EXPECT_EQ(maxDiff(dst, cv::Mat(full, CV_32FC1, cv::Scalar(5))), 0);
        }
    }
}

// A point a hair below a texel centre: x - floor(x) rounds to 1 in float and
// Lanczos' sinc meets 0/0 there (found by the hypothesis property test).
TEST(ReliabilityTextures, InterpolationJustBelowATexelCentre) {
    const cv::Mat src(3, 3, CV_32FC1, cv::Scalar(0.25));
    for (int interpolation : {cv::INTER_NEAREST, cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4})
        for (const cv::Matx33d& toSource : {cv::Matx33d(1, 0, 0, 0, 1, -1e-9, 0, 0, 1),
                                            cv::Matx33d(1, 0, -1e-30, 0, 1, 0, 0, 0, 1),
                                            cv::Matx33d(1, 0, 1e-9, 0, 1, 1e-30, 0, 0, 1)}) {
            cv::Mat dst;
            mw::warpPerspective(src, dst, toSource, src.size(), interpolation | cv::WARP_INVERSE_MAP,
                                cv::BORDER_REPLICATE);
            EXPECT_LE(maxDiff(dst, src), 1e-6) << "interpolation " << interpolation << " M " << toSource;
        }
}

// A float texture holding NaN and Inf: pixels whose footprints avoid them stay finite.
TEST(ReliabilityTextures, NaNAndInfStayLocal) {
    cv::Mat src(64, 64, CV_32FC1, cv::Scalar(1));
    src.at<float>(40, 40) = std::numeric_limits<float>::quiet_NaN();
    src.at<float>(10, 50) = std::numeric_limits<float>::infinity();
    const cv::Point2f bad[] = {{40, 40}, {50, 10}};
    for (int filter : kFilters)
        for (int interpolation : {cv::INTER_NEAREST, cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4}) {
            cv::Mat same;
            mw::warpPerspective(src, same, cv::Matx33d::eye(), cv::Size(), interpolation, cv::BORDER_REPLICATE,
                                cv::Scalar(), withFilter(filter));
            // Identity: only the two pixels themselves are not 1.
            cv::Mat ones = same.clone();
            ones.at<float>(40, 40) = ones.at<float>(10, 50) = 1.0f;
            EXPECT_EQ(maxDiff(ones, cv::Mat(ones.size(), CV_32F, cv::Scalar(1))), 0)
                << "identity, filter " << filter << " interpolation " << interpolation;
            // A 2x shrink: pixels whose source centre is 16 texels or more
            // from both stay 1.
            cv::Mat half;
            mw::warpPerspective(src, half, cv::Matx33d(0.5, 0, 0, 0, 0.5, 0, 0, 0, 1), cv::Size(32, 32),
                                interpolation, cv::BORDER_REPLICATE, cv::Scalar(), withFilter(filter));
            for (int y = 0; y < half.rows; ++y)
                for (int x = 0; x < half.cols; ++x) {
                    const cv::Point2f c(2 * x + 0.5f, 2 * y + 0.5f);
                    if (cv::norm(c - bad[0]) >= 16 && cv::norm(c - bad[1]) >= 16) {
                        ASSERT_NEAR(half.at<float>(y, x), 1.0f, 1e-6) << "shrink at " << x << "," << y << " filter "
                                                               << filter << " interpolation " << interpolation;
                    }
                }
        }
}

// ---------------------------------------------------------------------------
// Concurrency and determinism.

struct Job {
    cv::Matx33d M;
    cv::Size dsize;
    int filter, border, type;
};

std::vector<Job> jobs() {
    std::vector<Job> v;
    const cv::Matx33d maps[] = {cv::Matx33d(0.9, 0.2, 3, -0.1, 0.8, 5, 0.001, 0.002, 1),
                                cv::Matx33d(0.3, 0, 1, 0, 0.3, 2, 0, 0.004, 1),
                                cv::Matx33d(2.5, 0.4, -20, 0.3, 2.1, -10, 0, 0, 1),
                                cv::Matx33d(1, 0.3, -5, 0, 1, -3, 0.0, 0.02, -0.5)};
    int i = 0;
    for (const cv::Matx33d& M : maps)
        for (int filter : kFilters)
            v.push_back({M, cv::Size(97 + 13 * i, 61 + 7 * i), filter, kBorders[i % 6], i % 2 ? CV_32FC3 : CV_8UC3}),
                ++i;
    return v;
}

cv::Mat run(const mw::Mipmap& pyramid, const Job& j) {
    cv::Mat dst(j.dsize, pyramid.type(), cv::Scalar::all(17));
    mw::warpPerspective(pyramid, dst, j.M, j.dsize, cv::INTER_LINEAR, j.border, cv::Scalar(10, 20, 30),
                        withFilter(j.filter));
    return dst;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
    if (a.size() != b.size() || a.type() != b.type()) return false;
    for (int y = 0; y < a.rows; ++y)
        if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
    return true;
}

// Eight threads warp two shared pyramids; each call may itself run on
// OpenCV's pool (DefaultPool) or not (SerialPool, the run ThreadSanitizer
// checks, since Debian's OpenCV pool is TBB, which TSan cannot see into).
class ReliabilityConcurrency : public ::testing::TestWithParam<int> {};

TEST_P(ReliabilityConcurrency, SharedMipmapAcrossThreads) {
    const int saved = cv::getNumThreads();
    cv::setNumThreads(GetParam());
    const cv::Mat src8 = randomImage(cv::Size(211, 157), CV_8UC3, 7);
    cv::Mat src32;
    src8.convertTo(src32, CV_32F, 1.0 / 255);
    const mw::Mipmap pyramids[] = {mw::Mipmap(src8), mw::Mipmap(src32)};
    const std::vector<Job> all = jobs();
    std::vector<cv::Mat> reference;
    for (const Job& j : all) reference.push_back(run(pyramids[j.type == CV_32FC3], j));

    const int kThreads = 8, kRounds = 3;
    std::vector<int> mismatches(kThreads, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            for (int r = 0; r < kRounds; ++r)
                for (size_t i = 0; i < all.size(); ++i) {
                    const size_t k = (i + t) % all.size(); // threads start at different jobs
                    mismatches[t] += !identical(run(pyramids[all[k].type == CV_32FC3], all[k]), reference[k]);
                }
        });
    for (std::thread& th : threads) th.join();
    for (int t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
    cv::setNumThreads(saved);
}

INSTANTIATE_TEST_SUITE_P(Reliability, ReliabilityConcurrency, ::testing::Values(-1, 1),
                         [](const ::testing::TestParamInfo<int>& info) {
                             return std::string(info.param == 1 ? "SerialPool" : "DefaultPool");
                         });

TEST(ReliabilityDeterminism, SameBitsForAnyThreadCount) {
    const cv::Mat src = randomImage(cv::Size(301, 203), CV_32FC3, 3);
    const int saved = cv::getNumThreads();
    cv::setNumThreads(1);
    const mw::Mipmap serialPyramid(src);
    std::vector<cv::Mat> reference;
    for (const Job& j : jobs()) reference.push_back(run(serialPyramid, j));
    for (int threads : {2, 3, 8, 1}) {
        cv::setNumThreads(threads);
        for (int repeat = 0; repeat < 2; ++repeat) {
            const mw::Mipmap pyramid(src);
            for (int k = 0; k < serialPyramid.levels(); ++k)
                EXPECT_TRUE(identical(pyramid.level(k), serialPyramid.level(k))) << threads << " threads, level " << k;
            const std::vector<Job> all = jobs();
            for (size_t i = 0; i < all.size(); ++i)
                EXPECT_TRUE(identical(run(pyramid, all[i]), reference[i])) << threads << " threads, job " << i;
        }
    }
    cv::setNumThreads(saved);
}

} // namespace
