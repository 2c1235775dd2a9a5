// The benchmarks' workloads (issue 17), shared by mipwarp_bench and
// mipwarp_micro: a texture size, a destination size and the
// destination-to-source homographies (used with WARP_INVERSE_MAP) that one
// timed call warps one after the other.
#ifndef MIPWARP_BENCH_WORKLOADS_HPP
#define MIPWARP_BENCH_WORKLOADS_HPP

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace bench {

struct Workload {
    char name;
    int texture;                  //!< the square texture's side
    cv::Size dst;                 //!< the destination's size
    std::vector<cv::Matx33d> H;   //!< destination to source, warped in turn by one call
};

//! The augmentation workload (c): kAugmentations random perspectives of a
//! kAugmentTexture^2 image to kAugmentDst^2, as a training pipeline calls it.
constexpr int kAugmentTexture = 512, kAugmentDst = 224, kAugmentations = 200;

//! The matrix that takes the destination's outer edges, at -1/2 and size - 1/2,
//! to the quad `src` (clockwise from the top-left).
inline cv::Matx33d quadMatrix(cv::Size dst, const std::vector<cv::Point2f>& src) {
    const float W = dst.width - 0.5f, H = dst.height - 0.5f;
    const std::vector<cv::Point2f> corners = {{-0.5f, -0.5f}, {W, -0.5f}, {W, H}, {-0.5f, H}};
    return cv::Matx33d(cv::getPerspectiveTransform(corners, src));
}

//! (c): a random square crop of 3/4 to all of the texture's side, turned by up
//! to 20 degrees and shrunk to fit, each corner then moved by up to 8% of its
//! side (albumentations' Perspective), inside the texture; a fixed seed.
inline std::vector<cv::Matx33d> augmentations(int n) {
    cv::RNG rng(17);
    const cv::Size dst(kAugmentDst, kAugmentDst);
    std::vector<cv::Matx33d> out;
    for (int i = 0; i < kAugmentations; ++i) {
        const double angle = rng.uniform(-20.0, 20.0) * CV_PI / 180, c = std::cos(angle), s = std::sin(angle);
        const double side = rng.uniform(0.75, 1.0) * (n - 1) / (std::abs(c) + std::abs(s)) / 1.16;
        const double reach = (std::abs(c) + std::abs(s)) * side * 0.58; // half the turned square's box, jitter included
        const cv::Point2d centre(rng.uniform(reach, n - 1 - reach), rng.uniform(reach, n - 1 - reach));
        std::vector<cv::Point2f> src;
        for (const cv::Point2d corner : {cv::Point2d(-1, -1), cv::Point2d(1, -1), cv::Point2d(1, 1), cv::Point2d(-1, 1)}) {
            const cv::Point2d jitter(rng.uniform(-0.16, 0.16), rng.uniform(-0.16, 0.16));
            const cv::Point2d p = (corner + jitter) * (side / 2);
            src.emplace_back(cv::Point2f(centre + cv::Point2d(c * p.x - s * p.y, s * p.x + c * p.y)));
        }
        out.push_back(quadMatrix(dst, src));
    }
    return out;
}

//! The 2x shrink of workload (t): destination pixel x at source 2 x + 1/2.
inline cv::Matx33d tinyShrink() { return cv::Matx33d(2, 0, 0.5, 0, 2, 0.5, 0, 0, 1); }

//! A workload by name; `n` is the texture side of (a), (b), (d) and (e),
//! whose quads are drawn for 4096 and scale with it.
inline Workload workload(char name, int n) {
    const cv::Size hd(1920, 1080);
    const float s = n / 4096.0f;
    std::vector<cv::Point2f> src;
    switch (name) {
    case 'a': // ground plane: 1 texel per pixel across the bottom row, 2.1 x 8 at the top
        src = {{0, 0}, {4095, 0}, {3007.5f, 4095}, {1087.5f, 4095}};
        break;
    case 'b': // a document in keystone perspective: about 2x across, 3.3-3.8x down
        src = {{300, 250}, {3800, 120}, {3950, 3950}, {150, 3800}};
        break;
    case 'c':
        return Workload{name, kAugmentTexture, cv::Size(kAugmentDst, kAugmentDst), augmentations(kAugmentTexture)};
    case 'd': // a uniform 2x shrink per axis, 3840x2160 to 1920x1080 (4x fewer pixels)
        src = {{128, 968}, {3968, 968}, {3968, 3128}, {128, 3128}};
        break;
    case 'e': // a uniform 2x magnification
        src = {{1000, 1000}, {1960, 1000}, {1960, 1540}, {1000, 1540}};
        break;
    case 't': // the fixed cost of a call: 1000 warps of an 8x8 texture to 4x4, a 2x shrink
        return Workload{name, 8, cv::Size(4, 4), std::vector<cv::Matx33d>(1000, tinyShrink())};
    default: throw std::runtime_error(std::string("unknown workload ") + name);
    }
    for (auto& p : src) p = p * s;
    return Workload{name, n, hd, {quadMatrix(hd, src)}};
}

//! Footprint side sqrt(|det J|) in texels, lowest and highest over the
//! destination's corners and centre of every matrix: the minification a workload spans.
inline std::pair<double, double> scaleRange(const Workload& w) {
    double lo = 1e300, hi = 0;
    for (const cv::Matx33d& H : w.H)
        for (double y : {0.0, w.dst.height / 2.0, w.dst.height - 1.0})
            for (double x : {0.0, w.dst.width / 2.0, w.dst.width - 1.0}) {
                const auto map = [&](double X, double Y) {
                    const cv::Vec3d q = H * cv::Vec3d(X, Y, 1);
                    return cv::Vec2d(q[0] / q[2], q[1] / q[2]);
                };
                const cv::Vec2d du = map(x + 0.5, y) - map(x - 0.5, y), dv = map(x, y + 0.5) - map(x, y - 0.5);
                const double side = std::sqrt(std::abs(du[0] * dv[1] - du[1] * dv[0]));
                lo = std::min(lo, side);
                hi = std::max(hi, side);
            }
    return {lo, hi};
}

//! A texture with detail at every scale: uniform noise, which is also the
//! worst case for any cache of decoded texels.
inline cv::Mat makeTexture(int n, int type) {
    cv::Mat tex(n, n, type);
    cv::RNG rng(12345);
    if (CV_MAT_DEPTH(type) == CV_8U) rng.fill(tex, cv::RNG::UNIFORM, 0, 256);
    else rng.fill(tex, cv::RNG::UNIFORM, 0.0, 1.0);
    return tex;
}

} // namespace bench

#endif
