// The pyramid: sizes, types, exact area weights at odd sizes.
#include "test_util.hpp"

#include <opencv2/imgproc.hpp>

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

// Every channel count on both paths of a level, cv::resize's exact 2x (1, 3
// and 4 channels, level 1 here) and mipwarp's loop (2 channels, and small
// integer levels: level 2 but for 4 channels), wide enough for vector loops
// and their tails; at 75x17 all but the last column and row of levels 1 and 2
// have four equal children.
TEST(Mipmap, EightBitLevelRoundsTheMeanInEveryChannelCount) {
    for (int cn = 1; cn <= 4; ++cn) {
        const mw::Mipmap pyr(randomImage(cv::Size(75, 17), CV_8UC(cn)));
        for (int k = 1; k <= 2; ++k) {
            const cv::Mat &below = pyr.level(k - 1), &level = pyr.level(k);
            for (int y = 0; y < level.rows - 1; ++y)
                for (int x = 0; x < level.cols - 1; ++x)
                    for (int c = 0; c < cn; ++c) {
                        const auto at = [&](int r, int col) { return (int)below.ptr<uchar>(r)[col * cn + c]; };
                        const int sum = at(2 * y, 2 * x) + at(2 * y, 2 * x + 1) + at(2 * y + 1, 2 * x) +
                                        at(2 * y + 1, 2 * x + 1);
                        ASSERT_EQ((int)level.ptr<uchar>(y)[x * cn + c], (sum + 2) / 4)
                            << cn << " channels, level " << k << ", texel " << x << ", " << y << " channel " << c;
                    }
        }
    }
}

// Float levels in every channel count (cv::resize for 1, 3 and 4 channels,
// mipwarp's loop for 2), wide enough for vector loops and their tails: every
// texel with four equal children is their mean.
TEST(Mipmap, FloatLevelIsTheMeanInEveryChannelCount) {
    for (int cn = 1; cn <= 4; ++cn) {
        const mw::Mipmap pyr(randomImage(cv::Size(75, 17), CV_32FC(cn)));
        const cv::Mat &below = pyr.level(0), &level = pyr.level(1);
        for (int y = 0; y < level.rows - 1; ++y)
            for (int x = 0; x < level.cols - 1; ++x)
                for (int c = 0; c < cn; ++c) {
                    const auto at = [&](int r, int col) { return below.ptr<float>(r)[col * cn + c]; };
                    const float mean = (at(2 * y, 2 * x) + at(2 * y, 2 * x + 1) + at(2 * y + 1, 2 * x) +
                                        at(2 * y + 1, 2 * x + 1)) / 4;
                    ASSERT_NEAR(level.ptr<float>(y)[x * cn + c], mean, 1e-6 * (1 + std::abs(mean)))
                        << cn << " channels, texel " << x << ", " << y << " channel " << c;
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
