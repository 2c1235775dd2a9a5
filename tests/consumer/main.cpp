// Links against a mipwarp found by find_package (installed, or its build tree) and warps one image.
#include <opencv2/mipwarp.hpp>

int main() {
    const cv::Mat src(64, 64, CV_8UC1, cv::Scalar(42));
    cv::Mat dst;
    cv::mipwarp::warpPerspective(src, dst, cv::Matx33d(0.5, 0, 0, 0, 0.5, 0, 0, 0, 1), cv::Size(32, 32));
    return dst.at<uchar>(10, 10) == 42 ? 0 : 1;
}
