// The pyramid: sizes, types, exact area weights at odd sizes.
#include "test_util.hpp"

#include "kernel_builds.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace mipwarp_test;
namespace mw = cv::mipwarp;

TEST(Mipmap, LevelSizesRoundUpToOneByOne) {
    const mw::Mipmap pyr(randomImage(cv::Size(37, 10), CV_8UC3));
    ASSERT_EQ(pyr.levels(), 7); // 37 19 10 5 3 2 1
    const int widths[] = {37, 19, 10, 5, 3, 2, 1}, heights[] = {10, 5, 3, 2, 1, 1, 1};
    for (int i = 0; i < pyr.levels(); ++i) {
        EXPECT_EQ(pyr.level(i).size(), cv::Size(widths[i], heights[i])) << "level " << i;
        EXPECT_EQ(pyr.level(i).type(), CV_8UC3);
    }
    EXPECT_EQ(pyr.size(), cv::Size(37, 10));
    EXPECT_EQ(pyr.type(), CV_8UC3);
}

TEST(Mipmap, LevelZeroSharesTheSource) {
    const cv::Mat src = randomImage(cv::Size(16, 16), CV_32FC1);
    const mw::Mipmap pyr(src);
    EXPECT_EQ(pyr.level(0).data, src.data);
}

TEST(Mipmap, EvenLevelIsTheTwoByTwoMean) {
    const cv::Mat src = randomImage(cv::Size(32, 16), CV_32FC2);
    const mw::Mipmap pyr(src);
    cv::Mat expected;
    cv::resize(src, expected, cv::Size(16, 8), 0, 0, cv::INTER_AREA);
    EXPECT_LE(maxDiff(pyr.level(1), expected), 1e-6);
}

TEST(Mipmap, EightBitLevelRoundsTheMean) {
    const cv::Mat src = randomImage(cv::Size(8, 8), CV_8UC1);
    const mw::Mipmap pyr(src);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            const int sum = src.at<uchar>(2 * y, 2 * x) + src.at<uchar>(2 * y, 2 * x + 1) +
                            src.at<uchar>(2 * y + 1, 2 * x) + src.at<uchar>(2 * y + 1, 2 * x + 1);
            EXPECT_EQ(pyr.level(1).at<uchar>(y, x), (sum + 2) / 4);
        }
}

//! The mean of a texel's four equal children, as a level holds it: integers
//! rounded half up, floats summed in pairs (so that equal children give
//! exactly their value).
template <typename T>
T meanOfFour(T a, T b, T c, T d) {
    if constexpr (std::is_integral<T>::value) return (T)((a + b + c + d + 2) >> 2);
    else return ((a + b) + (c + d)) * T(0.25);
}

//! Every texel of levels 1 and up whose four children cover equal areas (all
//! but the last column and row of a level whose level below is odd or cut
//! short by the image's end) equals meanOfFour of them, to the bit; the
//! first mismatch, or "".
template <typename T>
std::string firstTexelNotTheMean(const mw::Mipmap& pyr) {
    const int cn = pyr.level(0).channels();
    for (int k = 1; k < pyr.levels(); ++k) {
        const cv::Mat &below = pyr.level(k - 1), &level = pyr.level(k);
        // Children cover equal areas where both exist and the second is not cut short by the image's end.
        const int span = 1 << (k - 1);
        const auto even = [&](int n, int full) { return n % 2 == 0 && full - (n - 1) * span < span ? n / 2 - 1 : n / 2; };
        const int rows = even(below.rows, pyr.size().height), cols = even(below.cols, pyr.size().width);
        for (int y = 0; y < rows; ++y)
            for (int x = 0; x < cols; ++x)
                for (int c = 0; c < cn; ++c) {
                    const auto at = [&](int r, int col) { return below.ptr<T>(r)[col * cn + c]; };
                    const T mean = meanOfFour<T>(at(2 * y, 2 * x), at(2 * y, 2 * x + 1), at(2 * y + 1, 2 * x),
                                                 at(2 * y + 1, 2 * x + 1));
                    if (!(level.ptr<T>(y)[x * cn + c] == mean))
                        return cv::format("level %d, texel %d, %d, channel %d: %g, the mean %g", k, x, y, c,
                                          (double)level.ptr<T>(y)[x * cn + c], (double)mean);
                }
    }
    return "";
}

// Every channel count, 8-bit and float, at sizes wide enough for every
// build's vectors and their tails (75 = 64 + 11) and tall enough for several
// of the bands the pyramid is built in (300 rows: 9 bands of 32, and the
// levels above them): every texel with four equal children is their mean,
// the same bits on every level.
TEST(Mipmap, EveryTexelWithEqualChildrenIsTheirMean) {
    for (const cv::Size size : {cv::Size(75, 17), cv::Size(45, 300), cv::Size(131, 64)})
        for (int cn = 1; cn <= 5; ++cn) {
            const mw::Mipmap bytes(randomImage(size, CV_8UC(cn)));
            EXPECT_EQ(firstTexelNotTheMean<uchar>(bytes), "") << size << ", 8-bit, " << cn << " channels";
            const mw::Mipmap floats(randomImage(size, CV_32FC(cn)));
            EXPECT_EQ(firstTexelNotTheMean<float>(floats), "") << size << ", float, " << cn << " channels";
        }
    cv::RNG rng(3);
    for (const int type : {CV_16UC3, CV_16SC1, CV_64FC3}) {
        const int depth = CV_MAT_DEPTH(type);
        cv::Mat src(70, 45, type);
        rng.fill(src, cv::RNG::UNIFORM, depth == CV_16S ? -32768 : 0, depth == CV_64F ? 1 : 65536);
        const mw::Mipmap pyr(src);
        const std::string bad = depth == CV_16U   ? firstTexelNotTheMean<ushort>(pyr)
                                : depth == CV_16S ? firstTexelNotTheMean<short>(pyr)
                                                  : firstTexelNotTheMean<double>(pyr);
        EXPECT_EQ(bad, "") << cv::typeToString(type);
    }
}

// The bands of rows run on parallel_for_: any thread count gives the same levels.
TEST(Mipmap, LevelsAreTheSameOnAnyNumberOfThreads) {
    const cv::Mat src = randomImage(cv::Size(333, 1000), CV_32FC3);
    const int threads = cv::getNumThreads();
    cv::setNumThreads(1);
    const mw::Mipmap one(src);
    cv::setNumThreads(2);
    const mw::Mipmap two(src);
    cv::setNumThreads(threads);
    for (int k = 1; k < one.levels(); ++k) EXPECT_EQ(cv::norm(one.level(k), two.level(k), cv::NORM_INF), 0) << k;
}

// Each build's row of parents (KernelBuild::reduceRow) against the mean of
// four, to the bit, in every depth and channel count, at every length up to
// past a vector of AVX-512's (64 bytes): the vector loops and their tails.
TEST(Mipmap, EveryBuildReducesARowAsTheMeanOfFour) {
    cv::RNG rng(5);
    for (const mw::KernelBuild& build : mw::kernelBuilds()) {
        if (!build.supported) continue;
        for (const int depth : {CV_8U, CV_16U, CV_16S, CV_32F, CV_64F})
            for (int cn = 1; cn <= 5; ++cn)
                for (int n = 0; n <= 70; ++n) {
                    const int type = CV_MAKETYPE(depth, cn);
                    cv::Mat children(2, std::max(2 * n, 1), type), parents(1, std::max(n, 1), type);
                    rng.fill(children, cv::RNG::UNIFORM, depth == CV_16S ? -32768 : 0,
                             depth == CV_8U ? 256 : depth == CV_32F || depth == CV_64F ? 1 : 65536);
                    const cv::Mat sentinel = parents.clone();
                    build.reduceRow(type, children.ptr(0), children.ptr(1), parents.ptr(), n);
                    cv::Mat expected = sentinel.clone();
                    const auto reference = [&](auto t) {
                        using T = decltype(t);
                        const T *top = children.ptr<T>(0), *bottom = children.ptr<T>(1);
                        for (int i = 0; i < n * cn; ++i) {
                            const int j = 2 * i - i % cn;
                            expected.ptr<T>()[i] = meanOfFour<T>(top[j], top[j + cn], bottom[j], bottom[j + cn]);
                        }
                    };
                    switch (depth) {
                    case CV_8U: reference(uchar()); break;
                    case CV_16U: reference(ushort()); break;
                    case CV_16S: reference(short()); break;
                    case CV_32F: reference(float()); break;
                    default: reference(double()); break;
                    }
                    // Compared as bytes: the parents, and nothing written past them.
                    const cv::Mat a(1, (int)(parents.total() * parents.elemSize()), CV_8U, parents.data);
                    const cv::Mat b(1, (int)(expected.total() * expected.elemSize()), CV_8U, expected.data);
                    ASSERT_EQ(cv::norm(a, b, cv::NORM_INF), 0)
                        << build.name << ", " << cv::typeToString(type) << ", " << n << " parents";
                }
    }
}

//! Every NaN of a float image as the quiet NaN.
void canonicalNaNs(cv::Mat& m) {
    cv::Mat flat = m.reshape(1);
    for (int i = 0; i < (int)flat.total(); ++i) {
        if (m.depth() == CV_32F && std::isnan(flat.ptr<float>()[i]))
            flat.ptr<float>()[i] = std::numeric_limits<float>::quiet_NaN();
        if (m.depth() == CV_64F && std::isnan(flat.ptr<double>()[i]))
            flat.ptr<double>()[i] = std::numeric_limits<double>::quiet_NaN();
    }
}

//! The mean of a parent's children that are not NaN, as the pyramid takes
//! it where one is NaN (docs/reliability.md): the first of them
//! plus the mean of the others' differences from it, in double, rounded once;
//! NaN where all four are. Four valid children: meanOfFour.
template <typename T>
T meanOfValid(T a, T b, T c, T d) {
    if (!std::isnan(a) && !std::isnan(b) && !std::isnan(c) && !std::isnan(d)) return meanOfFour<T>(a, b, c, d);
    int n = 0;
    double base = 0, sum = 0;
    for (const T v : {a, b, c, d})
        if (!std::isnan(v)) {
            if (n++ == 0) base = v;
            else sum += (double)v - base;
        }
    return n == 0 ? std::numeric_limits<T>::quiet_NaN() : (T)(base + sum / n);
}

// A parent of three valid children and a NaN is their mean, exactly, with
// the NaN in each of the four places; of four NaN, NaN. At an odd edge, a
// NaN child is left out of the area-weighted mean too.
TEST(Mipmap, ParentLeavesNaNChildrenOut) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int hole = 0; hole < 4; ++hole) {
        // Each three of 1, 4, 7, 10 have an exact mean: 7, 6, 5, 4.
        cv::Mat src = (cv::Mat_<float>(2, 2) << 1, 4, 7, 10);
        src.at<float>(hole / 2, hole % 2) = nan;
        EXPECT_EQ(mw::Mipmap(src).level(1).at<float>(0, 0), (float)(7 - hole)) << "NaN child " << hole;
    }
    EXPECT_TRUE(std::isnan(mw::Mipmap(cv::Mat(2, 2, CV_32FC1, cv::Scalar(nan))).level(1).at<float>(0, 0)));
    // Level 2 of a 3x1 image weighs level 1's texels by the two and one pixels they cover.
    const mw::Mipmap edge(cv::Mat((cv::Mat_<double>(1, 3) << 1, nan, 8)));
    EXPECT_EQ(edge.level(1).at<double>(0, 0), 1.0);
    EXPECT_DOUBLE_EQ(edge.level(2).at<double>(0, 0), 10.0 / 3);
    const mw::Mipmap right(cv::Mat((cv::Mat_<float>(1, 3) << nan, nan, 8)));
    EXPECT_EQ(right.level(2).at<float>(0, 0), 8.0f);
}

// A constant image with NaN holes keeps its value on every level: each
// texel is the constant or, only where all it covers is NaN, NaN.
TEST(Mipmap, ConstantImageWithHolesStaysConstant) {
    for (const int type : {CV_32FC3, CV_64FC1}) {
        cv::Mat src(300, 75, type, cv::Scalar::all(0.3));
        cv::RNG rng(7);
        cv::Mat holes(src.size(), CV_8U);
        rng.fill(holes, cv::RNG::UNIFORM, 0, 4);
        src.setTo(cv::Scalar::all(std::numeric_limits<double>::quiet_NaN()), holes == 0);
        src(cv::Rect(8, 16, 16, 16)).setTo(cv::Scalar::all(std::numeric_limits<double>::quiet_NaN()));
        const mw::Mipmap pyr(src);
        for (int k = 1; k < pyr.levels(); ++k) {
            cv::Mat values = pyr.level(k).reshape(1).clone();
            const double value = type == CV_64FC1 ? 0.3 : (double)0.3f;
            cv::Mat as;
            values.convertTo(as, CV_64F);
            int nan = 0;
            for (int i = 0; i < (int)as.total(); ++i) {
                const double v = as.ptr<double>()[i];
                if (std::isnan(v)) {
                    ++nan;
                } else {
                    ASSERT_EQ(v, value) << cv::typeToString(type) << ", level " << k;
                }
            }
            // The 16x16 hole, at (8, 16), holds whole texels of levels 1 to 3;
            // from level 4 on each texel covers a valid pixel.
            if (k <= 3) EXPECT_GE(nan, (int)(256 >> (2 * k)) * src.channels()) << "level " << k;
            else EXPECT_EQ(nan, 0) << cv::typeToString(type) << ", level " << k;
        }
    }
}

// Each build's row of parents with NaN children, some and all, in both float
// depths and every channel count, at every length up to past a vector of
// AVX-512's: meanOfValid to the bit, and nothing written past the parents.
TEST(Mipmap, EveryBuildLeavesNaNChildrenOut) {
    cv::RNG rng(11);
    for (const mw::KernelBuild& build : mw::kernelBuilds()) {
        if (!build.supported) continue;
        for (const int depth : {CV_32F, CV_64F})
            for (int cn = 1; cn <= 5; ++cn)
                for (int n = 0; n <= 70; ++n) {
                    const int type = CV_MAKETYPE(depth, cn);
                    cv::Mat children(2, std::max(2 * n, 1), type), parents(1, std::max(n, 1), type);
                    rng.fill(children, cv::RNG::UNIFORM, 0, 1);
                    // A child in four NaN, so that parents of 0 to 4 NaN children all occur.
                    cv::Mat holes(children.size(), CV_8UC(cn));
                    rng.fill(holes, cv::RNG::UNIFORM, 0, 4);
                    children.reshape(1).setTo(std::numeric_limits<double>::quiet_NaN(), holes.reshape(1) == 0);
                    cv::Mat expected = parents.clone();
                    build.reduceRow(type, children.ptr(0), children.ptr(1), parents.ptr(), n);
                    const auto reference = [&](auto t) {
                        using T = decltype(t);
                        const T *top = children.ptr<T>(0), *bottom = children.ptr<T>(1);
                        for (int i = 0; i < n * cn; ++i) {
                            const int j = 2 * i - i % cn;
                            expected.ptr<T>()[i] = meanOfValid<T>(top[j], top[j + cn], bottom[j], bottom[j + cn]);
                        }
                    };
                    if (depth == CV_32F) reference(float());
                    else reference(double());
                    // Compared as bytes, every NaN as one NaN (its sign and payload follow operand order).
                    canonicalNaNs(parents);
                    canonicalNaNs(expected);
                    const cv::Mat a(1, (int)(parents.total() * parents.elemSize()), CV_8U, parents.data);
                    const cv::Mat b(1, (int)(expected.total() * expected.elemSize()), CV_8U, expected.data);
                    ASSERT_EQ(cv::norm(a, b, cv::NORM_INF), 0)
                        << build.name << ", " << cv::typeToString(type) << ", " << n << " parents";
                }
    }
}

// With exact area weights the single texel of the top level is the mean of
// the whole image, whatever the size.
TEST(Mipmap, TopLevelIsTheMeanAtOddSizes) {
    for (const cv::Size size : {cv::Size(37, 10), cv::Size(5, 3), cv::Size(1, 9), cv::Size(255, 1)}) {
        const cv::Mat src = randomImage(size, CV_64FC3);
        const mw::Mipmap pyr(src);
        const cv::Mat& top = pyr.level(pyr.levels() - 1);
        ASSERT_EQ(top.size(), cv::Size(1, 1));
        const cv::Scalar mean = cv::mean(src);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(top.at<cv::Vec3d>(0, 0)[c], mean[c], 1e-12) << size;
    }
}

TEST(Mipmap, OddLastTexelAveragesOnlyWhatItCovers) {
    // Level 1 of a 3x1 image: texel 0 averages pixels 0 and 1, texel 1 is pixel 2 alone.
    const cv::Mat src = (cv::Mat_<float>(1, 3) << 1, 3, 8);
    const mw::Mipmap pyr(src);
    EXPECT_FLOAT_EQ(pyr.level(1).at<float>(0, 0), 2.f);
    EXPECT_FLOAT_EQ(pyr.level(1).at<float>(0, 1), 8.f);
    // Level 2 weighs them by the two and one pixels they cover.
    EXPECT_FLOAT_EQ(pyr.level(2).at<float>(0, 0), 4.f);
}

TEST(Mipmap, OneByOneSourceHasOneLevel) {
    const mw::Mipmap pyr(cv::Mat(1, 1, CV_16UC4, cv::Scalar(1, 2, 3, 4)));
    EXPECT_EQ(pyr.levels(), 1);
}
