#include <gtest/gtest.h>
#include <opencv2/mipwarp.hpp>
TEST(Smoke, Identity) {
    cv::Mat src(64, 48, CV_8UC3);
    cv::randu(src, 0, 255);
    cv::Mat dst;
    cv::mipwarp::warpPerspective(src, dst, cv::Matx33d::eye(), cv::Size());
    EXPECT_EQ(cv::norm(src, dst, cv::NORM_INF), 0);
}
