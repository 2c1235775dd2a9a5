// Undistorts and rectifies a synthetic fisheye view of a checkerboard with
// cv::remap and cv::mipwarp::remap, and scores both against a supersampled
// reference.
//
// The scene is a plane at z = 1 in front of a fisheye camera (cv::fisheye's
// model, K and D below) with checkerboard bands whose squares grow from the
// centre outwards. The fisheye image is rendered with 4x4 samples per pixel
// through cv::fisheye::undistortPoints. It is then rectified, as one camera of
// a stereo pair would be (a rotation R and a new, smaller camera matrix P),
// with the maps of cv::fisheye::initUndistortRectifyMap: they shrink the
// fisheye's centre about 5x, which is where cv::remap aliases. The reference
// is the same remap done at 8x8 samples per output pixel and box-filtered.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/mipwarp.hpp>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace {

const cv::Size kFisheyeSize(1024, 1024);
const cv::Matx33d kK(320, 0, 511.5, 0, 320, 511.5, 0, 0, 1);
const cv::Vec4d kD(0.06, -0.01, 0.0, 0.0);
const cv::Size kRectifiedSize(200, 150);
const cv::Matx33d kP(60, 0, 99.5, 0, 60, 74.5, 0, 0, 1);
const int kSupersampling = 8;

//! The scene on the plane z = 1 at normalised point (X, Y): checkerboard bands
//! with squares of 0.008 to 0.06 (2.5 to 19 fisheye pixels at the centre),
//! grey beyond |X|, |Y| = 1.5.
float scene(double X, double Y) {
    const double r = std::max(std::abs(X), std::abs(Y));
    if (r >= 1.5) return 0.5f;
    const double square = r < 0.3 ? 0.008 : r < 0.6 ? 0.016 : r < 1.0 ? 0.03 : 0.06;
    const long i = (long)std::floor(X / square), j = (long)std::floor(Y / square);
    return ((i + j) & 1) ? 0.9f : 0.1f;
}

//! The fisheye image, 8 bits, each pixel the mean of 4x4 rays through it.
cv::Mat renderFisheye() {
    const int s = 4;
    std::vector<cv::Point2d> samples;
    samples.reserve((size_t)kFisheyeSize.area() * s * s);
    for (int y = 0; y < kFisheyeSize.height; ++y)
        for (int x = 0; x < kFisheyeSize.width; ++x)
            for (int j = 0; j < s; ++j)
                for (int i = 0; i < s; ++i) samples.emplace_back(x - 0.5 + (i + 0.5) / s, y - 0.5 + (j + 0.5) / s);
    std::vector<cv::Point2d> rays;
    cv::fisheye::undistortPoints(samples, rays, kK, kD);
    cv::Mat img(kFisheyeSize, CV_8UC1);
    size_t n = 0;
    for (int y = 0; y < kFisheyeSize.height; ++y)
        for (int x = 0; x < kFisheyeSize.width; ++x) {
            double sum = 0;
            for (int k = 0; k < s * s; ++k, ++n) {
                // Rays beyond 76 degrees miss the checkerboard (and near 90
                // degrees undistortPoints cannot place them on the plane).
                const cv::Point2d d = samples[n] - cv::Point2d(kK(0, 2), kK(1, 2));
                sum += std::hypot(d.x, d.y) / kK(0, 0) > 1.42 ? 0.5 : scene(rays[n].x, rays[n].y);
            }
            img.at<uchar>(y, x) = cv::saturate_cast<uchar>(255.0 * sum / (s * s));
        }
    return img;
}

//! The rectifying maps for a camera matrix P and an output size.
void rectifyMaps(const cv::Matx33d& P, cv::Size size, cv::Mat& mapx, cv::Mat& mapy) {
    const double angle = 10.0 * CV_PI / 180; // the rectifying rotation, about the y axis
    const cv::Matx33d R(std::cos(angle), 0, std::sin(angle), 0, 1, 0, -std::sin(angle), 0, std::cos(angle));
    cv::fisheye::initUndistortRectifyMap(kK, kD, R, P, size, CV_32FC1, mapx, mapy);
}

//! The reference: cv::remap at s x s samples per output pixel, in float, then
//! the mean of each pixel's samples.
cv::Mat reference(const cv::Mat& fisheye) {
    const double s = kSupersampling;
    // Output pixel (x, y) covers the fine pixels s x .. s x + s - 1, whose
    // centres sit at fine coordinate s (x + 1/2) - 1/2 for the pixel's centre.
    const cv::Matx33d Ps(s * kP(0, 0), 0, s * (kP(0, 2) + 0.5) - 0.5, 0, s * kP(1, 1), s * (kP(1, 2) + 0.5) - 0.5,
                         0, 0, 1);
    cv::Mat mapx, mapy, source, fine, ref;
    rectifyMaps(Ps, kRectifiedSize * kSupersampling, mapx, mapy);
    fisheye.convertTo(source, CV_32F);
    cv::remap(source, fine, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::resize(fine, ref, kRectifiedSize, 0, 0, cv::INTER_AREA);
    return ref;
}

double psnr(const cv::Mat& img, const cv::Mat& ref) {
    cv::Mat f;
    img.convertTo(f, CV_32F);
    const double mse = cv::norm(f, ref, cv::NORM_L2SQR) / (double)ref.total();
    return 10.0 * std::log10(255.0 * 255.0 / mse);
}

const char* const kHelp =
    "fisheye_rectify -- cv::remap against cv::mipwarp::remap on a synthetic fisheye undistortion\n"
    "Usage: fisheye_rectify [OUTPUT_FOLDER]\n"
    "    OUTPUT_FOLDER   an existing folder for the images, as PNG (default: none, the table alone)\n"
    "    --help          print this help and exit\n"
    "    --version       print the version and exit\n"
    "Example:\n"
    "  mkdir -p out/fisheye && fisheye_rectify out/fisheye\n";

double millisecondsOf(const std::function<void()>& run) {
    run(); // warm-up
    const int repeats = 5;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < repeats; ++i) run();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / repeats;
}

} // namespace

int main(int argc, char** argv) {
    const std::string arg = argc > 1 ? argv[1] : "";
    if (arg == "--help" || arg == "-h") {
        std::printf("%s", kHelp);
        return 0;
    }
    if (arg == "--version") {
        std::printf("fisheye_rectify %s\n", MIPWARP_VERSION);
        return 0;
    }
    if (argc > 2 || arg.rfind('-', 0) == 0) {
        std::fprintf(stderr, "fisheye_rectify: error: unknown argument '%s' (see --help)\n", argv[argc > 2 ? 2 : 1]);
        return 1;
    }
    const std::string outDir = arg;
    const cv::Mat fisheye = renderFisheye();
    const cv::Mat ref = reference(fisheye);
    cv::Mat mapx, mapy, fixed1, fixed2;
    rectifyMaps(kP, kRectifiedSize, mapx, mapy);
    // The fixed-point maps most pipelines keep (m1type CV_16SC2).
    cv::convertMaps(mapx, mapy, fixed1, fixed2, CV_16SC2);

    struct Method {
        const char* name;
        std::function<void(cv::Mat&)> run;
    };
    const auto mip = [&](int filter) {
        return [&, filter](cv::Mat& dst) {
            cv::mipwarp::WarpParams params;
            params.filter = filter;
            cv::mipwarp::remap(fisheye, dst, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_REPLICATE, cv::Scalar(),
                               params);
        };
    };
    const Method methods[] = {
        {"cv::remap INTER_LINEAR",
         [&](cv::Mat& dst) { cv::remap(fisheye, dst, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_REPLICATE); }},
        {"cv::remap INTER_CUBIC",
         [&](cv::Mat& dst) { cv::remap(fisheye, dst, mapx, mapy, cv::INTER_CUBIC, cv::BORDER_REPLICATE); }},
        {"cv::remap INTER_LINEAR, CV_16SC2 maps",
         [&](cv::Mat& dst) { cv::remap(fisheye, dst, fixed1, fixed2, cv::INTER_LINEAR, cv::BORDER_REPLICATE); }},
        {"mipwarp::remap FILTER_GAUSSIAN", mip(cv::mipwarp::FILTER_GAUSSIAN)},
        {"mipwarp::remap FILTER_GAUSSIAN, CV_16SC2 maps",
         [&](cv::Mat& dst) {
             cv::mipwarp::remap(fisheye, dst, fixed1, fixed2, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
         }},
        {"mipwarp::remap FILTER_TRILINEAR", mip(cv::mipwarp::FILTER_TRILINEAR)},
        {"mipwarp::remap FILTER_EWA", mip(cv::mipwarp::FILTER_EWA)},
    };

    std::printf("fisheye %dx%d (K f=%.0f, D=[%g %g %g %g]) rectified to %dx%d (f=%.0f), "
                "reference %dx%d samples per pixel\n\n",
                kFisheyeSize.width, kFisheyeSize.height, kK(0, 0), kD[0], kD[1], kD[2], kD[3],
                kRectifiedSize.width, kRectifiedSize.height, kP(0, 0), kSupersampling, kSupersampling);
    std::printf("| method | PSNR (dB) | time (ms) |\n|---|---|---|\n");
    for (const Method& m : methods) {
        cv::Mat dst;
        m.run(dst);
        const double ms = millisecondsOf([&] {
            cv::Mat d;
            m.run(d);
        });
        std::printf("| %s | %.2f | %.2f |\n", m.name, psnr(dst, ref), ms);
        if (!outDir.empty()) {
            std::string file = m.name;
            for (char& ch : file)
                if (!std::isalnum((unsigned char)ch)) ch = '_';
            cv::imwrite(outDir + "/" + file + ".png", dst);
        }
    }
    std::printf("\nThe mipwarp times include building the pyramid of the fisheye image, %.2f ms alone.\n",
                millisecondsOf([&] { cv::mipwarp::Mipmap pyramid(fisheye); }));
    if (!outDir.empty()) {
        cv::Mat ref8;
        ref.convertTo(ref8, CV_8U);
        cv::imwrite(outDir + "/fisheye.png", fisheye);
        cv::imwrite(outDir + "/reference.png", ref8);
    }
    return 0;
}
