// The default filter from phase tables (filter_gaussian_tables-inl.h) on
// affine maps of 8-bit images: within issue 30's bound of the exact filter
// (its oracle, MIPWARP_FILTER=EXACT) on every build this CPU runs, exact on
// constants and whole-texel translations, continuous with OpenCV's pixels at
// the hand-over, and the same for any thread count.
#include "test_util.hpp"

#include "forced_kernels.hpp"
#include "kernel_builds.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <string>

namespace mw = cv::mipwarp;
using namespace mipwarp_test;

namespace {

//! A 256 x 256 image with edges and texture: noise blurred by sigma 0.7
//! (content up to near Nyquist) over a few hard-edged discs.
cv::Mat scene(int type) {
    cv::Mat m = randomImage(cv::Size(256, 256), type, 30);
    cv::GaussianBlur(m, m, cv::Size(), 0.7);
    for (int i = 0; i < 6; ++i)
        cv::circle(m, cv::Point(40 + 35 * i, 60 + 25 * i), 12 + 4 * i, cv::Scalar::all(40 * i), cv::FILLED);
    return m;
}

//! The destination-to-source map of a rotation by `deg`, a shear by `shearDeg`
//! and scales (sx, sy) about the image's centre: the destination shrinks by
//! sx and sy.
cv::Matx23d shrinking(double deg, double shearDeg, double sx, double sy) {
    const double a = deg * CV_PI / 180, k = std::tan(shearDeg * CV_PI / 180);
    const cv::Matx22d R(std::cos(a), -std::sin(a), std::sin(a), std::cos(a));
    const cv::Matx22d A = R * cv::Matx22d(1, k, 0, 1) * cv::Matx22d(1 / sx, 0, 0, 1 / sy);
    const cv::Vec2d c(127.5, 127.5), t = c - A * c;
    return cv::Matx23d(A(0, 0), A(0, 1), t[0], A(1, 0), A(1, 1), t[1]);
}

cv::Mat warped(const cv::Mat& src, const cv::Matx23d& toSource, int flags = cv::INTER_LINEAR,
               int border = cv::BORDER_CONSTANT) {
    cv::Mat dst;
    mw::warpAffine(src, dst, cv::Mat(toSource), src.size(), flags | cv::WARP_INVERSE_MAP, border,
                   cv::Scalar::all(90));
    return dst;
}

//! RMS over all channels of a - b, in levels.
double rms(const cv::Mat& a, const cv::Mat& b) {
    cv::Mat d;
    cv::absdiff(a, b, d);
    d.convertTo(d, CV_32F);
    const cv::Mat squares = d.mul(d);
    return std::sqrt(cv::mean(squares.reshape(1)).val[0]);
}

struct Shape {
    double deg, shearDeg, sx, sy;
};
//! Rotations, shears and anisotropic scales between 0.3 and 0.8, and two in
//! the hand-over band (0.8 to 1), where both blend into OpenCV's pixels.
constexpr Shape kShapes[] = {{0, 0, 0.5, 0.5},   {17, 0, 0.6, 0.6},   {45, 0, 0.7, 0.7},  {120, 0, 0.78, 0.78},
                             {0, 10, 0.6, 0.6},  {30, 10, 0.75, 0.75}, {0, 0, 0.5, 0.79}, {63, 0, 0.8, 0.55},
                             {-20, 25, 0.3, 0.3}, {33, 0, 0.9, 0.9},   {0, 10, 0.85, 0.95}};

} // namespace

TEST(PhaseTables, EveryBuildIsWithinTheBoundOfTheExactFilter) {
    // Issue 30: within 0.25 levels RMS and 2 levels at most. The builds sum
    // in integers; only their covers' float rounding (FMA or not) may move a
    // weight by a unit, and so a pixel by a level from the SCALAR build's.
    for (int cn = 1; cn <= 4; ++cn) {
        const cv::Mat src = scene(CV_8UC(cn));
        for (const Shape& s : kShapes) {
            const cv::Matx23d M = shrinking(s.deg, s.shearDeg, s.sx, s.sy);
            cv::Mat exact, scalar;
            {
                const ExactFilter oracle;
                exact = warped(src, M);
            }
            {
                const ForcedKernels forced(mw::kernelBuilds().back().name);
                scalar = warped(src, M);
            }
            for (const mw::KernelBuild& b : mw::kernelBuilds()) {
                if (!b.supported) continue;
                const ForcedKernels forced(b.name);
                const cv::Mat tables = warped(src, M);
                const std::string what = std::string(b.name) + " cn " + std::to_string(cn) + " rotation " +
                                         std::to_string(s.deg) + " shear " + std::to_string(s.shearDeg) +
                                         " scales " + std::to_string(s.sx) + " " + std::to_string(s.sy);
                EXPECT_LE(rms(tables, exact), 0.25) << what;
                EXPECT_LE(maxDiff(tables, exact), 2) << what;
                // Not vacuous: the tables move some pixels off the exact filter's.
                EXPECT_GT(rms(tables, exact), 0.0) << what;
                EXPECT_LE(maxDiff(tables, scalar), 1) << what;
            }
        }
    }
}

TEST(PhaseTables, AConstantImageStaysExactlyConstant) {
    // The weights of every phase sum to exactly 2^14.
    for (int cn = 1; cn <= 4; ++cn) {
        const cv::Mat src(256, 256, CV_8UC(cn), cv::Scalar(137, 3, 255, 64));
        for (const Shape& s : kShapes) {
            const cv::Mat dst = warped(src, shrinking(s.deg, s.shearDeg, s.sx, s.sy), cv::INTER_LINEAR,
                                       cv::BORDER_REPLICATE);
            EXPECT_EQ(maxDiff(dst, src), 0) << "cn " << cn << " rotation " << s.deg << " scale " << s.sx;
        }
        // The hand-over band, where the filter blends into OpenCV's pixels.
        const cv::Mat band = warped(src, shrinking(33, 0, 0.9, 0.9), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
        EXPECT_EQ(maxDiff(band, src), 0) << "cn " << cn << " in the band";
    }
}

TEST(PhaseTables, TranslationsByWholeTexelsShiftExactly) {
    // A map of dyadic entries, so that a whole-texel offset changes no rounding:
    // the source moved by (dx, dy) texels inside a larger canvas and the map
    // moved with it give the same pixels.
    const cv::Mat src = scene(CV_8UC3);
    const cv::Matx23d M(333 / 256.0, 70 / 256.0, 20.25, -70 / 256.0, 333 / 256.0, 40.5);
    const int dx = 7, dy = 3;
    cv::Mat canvas(src.rows + 20, src.cols + 20, src.type(), cv::Scalar::all(0));
    src.copyTo(canvas(cv::Rect(dx, dy, src.cols, src.rows)));
    const cv::Matx23d moved(M(0, 0), M(0, 1), M(0, 2) + dx, M(1, 0), M(1, 1), M(1, 2) + dy);
    const cv::Size dsize(120, 120); // every footprint well inside the source
    cv::Mat a, b;
    mw::warpAffine(src, a, cv::Mat(M), dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    mw::warpAffine(canvas, b, cv::Mat(moved), dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    EXPECT_EQ(maxDiff(a, b), 0);
    const ExactFilter oracle;
    cv::Mat exact;
    mw::warpAffine(src, exact, cv::Mat(M), dsize, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    EXPECT_GT(rms(a, exact), 0.0) << "the tables took no pixel";
}

TEST(PhaseTables, TheHandOverIsContinuousWithOpenCVsPixels) {
    // Across a footprint of one texel (s = 1) OpenCV's warp takes the
    // magnified side; on the other the band blends the filter into OpenCV's
    // pixels (the WarpPlan's region), so that just past s = 1 the pixels are
    // OpenCV's to the rounding. (Issue 29: the partner was mipwarp's
    // bilinear, up to (|Ix| + |Iy|) / 64 away from OpenCV's.) The interior
    // only: footprints that reach outside the source take the exact path.
    const cv::Mat src = randomImage(cv::Size(256, 256), CV_8UC3, 29);
    const cv::Rect interior(48, 48, 160, 160);
    for (const double deg : {0.0, 17.0, 45.0}) {
        const cv::Matx23d M = shrinking(deg, 0, 1 - 1e-5, 1 - 1e-5);
        cv::Mat openCVs;
        cv::warpAffine(src, openCVs, cv::Mat(M), src.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
        EXPECT_LE(maxDiff(warped(src, M)(interior), openCVs(interior)), 1) << "rotation " << deg;
        // A ramp of shrinks through s = 1: the step across the hand-over
        // is no larger than its neighbours'.
        const double ramp[] = {1.002, 1.001, 1 + 1e-6, 1 - 1e-6, 0.999, 0.998};
        double steps[5];
        for (int i = 0; i < 5; ++i)
            steps[i] = rms(warped(src, shrinking(deg, 0, ramp[i], ramp[i]))(interior),
                           warped(src, shrinking(deg, 0, ramp[i + 1], ramp[i + 1]))(interior));
        EXPECT_LE(steps[2], std::min({steps[0], steps[1], steps[3], steps[4]})) << "rotation " << deg;
    }
}

TEST(PhaseTables, TheOutputIsTheSameForAnyThreadCount) {
    const cv::Mat src = scene(CV_8UC3);
    cv::Mat big;
    cv::resize(src, big, cv::Size(1024, 1024), 0, 0, cv::INTER_CUBIC);
    cv::Mat one, many;
    const int threads = cv::getNumThreads();
    const cv::Matx23d M(1.4, 0.3, 10, -0.3, 1.4, 60);
    cv::setNumThreads(1);
    mw::warpAffine(big, one, cv::Mat(M), cv::Size(700, 700), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    cv::setNumThreads(4);
    mw::warpAffine(big, many, cv::Mat(M), cv::Size(700, 700), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
    cv::setNumThreads(threads);
    EXPECT_EQ(maxDiff(one, many), 0);
}
