// Helpers shared by the C++ tests: synthetic images, common homographies and
// the filters every test runs.
#ifndef MIPWARP_TEST_UTIL_HPP
#define MIPWARP_TEST_UTIL_HPP

#include <gtest/gtest.h>
#include <opencv2/mipwarp.hpp>

#include <limits>

namespace mipwarp_test {

//! Every FootprintFilter.
constexpr int kFilters[] = {cv::mipwarp::FILTER_GAUSSIAN, cv::mipwarp::FILTER_TRILINEAR, cv::mipwarp::FILTER_EWA};

//! The default WarpParams with `filter`.
inline cv::mipwarp::WarpParams withFilter(int filter) {
    cv::mipwarp::WarpParams p;
    p.filter = filter;
    return p;
}

//! Random image of the given type; values span the depth's usual range
//! (0..255 for 8U, 0..65535 for 16U, 0..1 for floats).
inline cv::Mat randomImage(cv::Size size, int type, uint64 seed = 1) {
    cv::Mat m(size, type);
    cv::RNG rng(seed);
    const int depth = CV_MAT_DEPTH(type);
    const double hi = depth == CV_8U ? 256 : depth == CV_16U ? 65536 : 1.0;
    rng.fill(m, cv::RNG::UNIFORM, 0, hi);
    return m;
}

//! The source-to-destination map of a uniform shrink by `s` that lines pixel
//! areas up like cv::resize: destination x covers source [s x, s (x + 1)).
inline cv::Matx33d shrinkBy(double s) {
    return cv::Matx33d(1 / s, 0, 0.5 / s - 0.5, 0, 1 / s, 0.5 / s - 0.5, 0, 0, 1);
}

//! A camera looking at the textured ground plane z = 0 (texel units) from
//! height h with pitch `pitchDeg` below the horizontal: the source-to-destination
//! homography for a `size` destination with focal length f pixels.
inline cv::Matx33d groundPlane(cv::Size size, double h, double pitchDeg, double f) {
    const double p = pitchDeg * CV_PI / 180;
    // Camera axes in world coordinates (x right, y forward, z up): right, down, forward.
    const cv::Vec3d right(1, 0, 0), forward(0, std::cos(p), -std::sin(p));
    const cv::Vec3d down = forward.cross(right);
    const cv::Vec3d eye(0, 0, h);
    const cv::Matx33d K(f, 0, (size.width - 1) / 2.0, 0, f, (size.height - 1) / 2.0, 0, 0, 1);
    const cv::Matx33d R(right[0], right[1], right[2], down[0], down[1], down[2], forward[0], forward[1], forward[2]);
    const cv::Vec3d t = -(R * eye);
    // World point (u, v, 0) -> camera R (u, v, 0) + t: columns r1, r2, t.
    const cv::Matx33d Rt(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
    return K * Rt;
}

//! Largest absolute difference, as a double; infinity where `a` holds NaN or
//! Inf, which cv::norm would let through.
inline double maxDiff(const cv::Mat& a, const cv::Mat& b) {
    if (!cv::checkRange(a)) return std::numeric_limits<double>::infinity();
    return cv::norm(a, b, cv::NORM_INF);
}

} // namespace mipwarp_test

#endif
