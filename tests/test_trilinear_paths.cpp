// FILTER_TRILINEAR's row kernel (trilinear_rows-inl.h) on every build this CPU
// runs (kernelBuilds(), forced one by one with MIPWARP_KERNELS), against the
// quad-based filter it stands in for, TrilinearFilter::apply, the fallback
// build's (its probe: kernel_builds.hpp) as the scalar reference, pixel by
// pixel on random homographies. Not to the
// bit: the kernel's lambda comes from the analytic Jacobian (the quad's
// corners give its central differences) and a polynomial log2; for 8-bit
// images its eight weights, blend included, are rounded to 1/16384 and summed
// in integers, for float images its reads are lerps. Each moves a pixel by
// far less than a grey level. Every lane of every build does the same
// arithmetic, so the builds agree to the bit.
#include <gtest/gtest.h>
#include <opencv2/mipwarp.hpp>

#include "filter_setup.hpp"
#include "homography_footprints.hpp"
#include "forced_kernels.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

namespace mw = cv::mipwarp;

namespace {

const cv::Size kDst(120, 90);

//! The warp of `src` under the destination-to-source matrix H on build `name`.
cv::Mat warpOn(const char* name, const cv::Mat& src, const cv::Matx33d& H, int interpolation, int border) {
    const mipwarp_test::ForcedKernels forced(name);
    mw::WarpParams params;
    params.filter = mw::FILTER_TRILINEAR;
    cv::Mat dst;
    mw::warpPerspective(src, dst, H, kDst, interpolation | cv::WARP_INVERSE_MAP, border, {}, params);
    return dst;
}

//! From 3x magnified to 8x shrunk, under perspective, inside a source of
//! `size`; under the modes that repeat it (BORDER_WRAP, BORDER_REFLECT*)
//! from anywhere in the first ten periods around it, and with a horizon
//! across the destination in half the cases.
cv::Matx33d randomHomography(cv::RNG& rng, cv::Size size, int border) {
    const double s = std::exp(rng.uniform(std::log(0.3), std::log(8.0)));
    const double a = rng.uniform(-0.6, 0.6);
    const bool repeats = border == cv::BORDER_WRAP || border == cv::BORDER_REFLECT || border == cv::BORDER_REFLECT_101;
    const double tilt = repeats && rng.uniform(0, 2) ? 0.02 : 0.003;
    const double periods = repeats ? 5.0 : 0.0;
    return cv::Matx33d(s * std::cos(a), -s * std::sin(a), rng.uniform(-periods, periods + 0.5) * size.width,
                       s * std::sin(a), s * std::cos(a), rng.uniform(-periods, periods + 0.5) * size.height,
                       rng.uniform(-tilt, tilt), rng.uniform(-tilt, tilt), 1.0);
}

//! The greatest difference from the reference and how many values equal it.
struct Agreement {
    double largest = 0;
    long values = 0, equal = 0;
};

//! TrilinearFilter::apply at every filtered pixel of `dst`, and the image's
//! mean at every pixel whose footprint is unbounded (FOOTPRINT_MEAN).
template <typename T, int CN>
void compareWithReference(const cv::Mat& src, const cv::Matx33d& H, int interpolation, int border, const cv::Mat& dst,
                          Agreement& agreement) {
    const mw::Mipmap pyramid(src);
    const cv::Mat& top = pyramid.level(pyramid.levels() - 1);
    mw::WarpParams params;
    params.filter = mw::FILTER_TRILINEAR;
    const mw::FilterSetup setup(params, interpolation);
    const mw::KernelProbes& reference = *mw::kernelBuilds().back().probes;
    const mw::HomographyFootprints footprints(H, src.size(), border);
    std::vector<mw::Quad> quads(kDst.width), filtered;
    std::vector<uchar> status(kDst.width);
    std::vector<cv::Point> at;
    std::vector<float> values, lambdas;
    const auto count = [&](T value, T expected) {
        const double d = std::abs((double)value - (double)expected);
        agreement.largest = std::max(agreement.largest, d);
        agreement.equal += d == 0;
        ++agreement.values;
    };
    for (int y = 0; y < kDst.height; ++y) {
        footprints.row(y, cv::Range(0, kDst.width), quads.data(), status.data());
        for (int x = 0; x < kDst.width; ++x) {
            if (status[x] == mw::FOOTPRINT_FILTER) filtered.push_back(quads[x]), at.emplace_back(x, y);
            if (status[x] == mw::FOOTPRINT_MEAN)
                for (int c = 0; c < CN; ++c) count(dst.ptr<T>(y)[x * CN + c], top.ptr<T>(0)[c]);
        }
    }
    // The whole destination in one call: each call pads the levels.
    values.resize(filtered.size() * CN);
    lambdas.resize(filtered.size());
    reference.trilinear(pyramid, setup, border, filtered.data(), (int)filtered.size(), values.data(), lambdas.data());
    for (size_t i = 0; i < at.size(); ++i) {
        // Magnification under INTER_CUBIC is a step at lambda = 0 (the
        // interpolation, then level 0's bilinear read), which the kernel's
        // lambda, within 1e-5 of the quad's, may put on the other side.
        if (interpolation != cv::INTER_LINEAR && std::abs(lambdas[i]) < 1e-4f) continue;
        for (int c = 0; c < CN; ++c)
            count(dst.ptr<T>(at[i].y)[at[i].x * CN + c], cv::saturate_cast<T>(values[i * CN + c]));
    }
}

//! Every build against the reference and against the last build, SCALAR.
template <typename T, int CN>
void expectEveryBuildMatchesTheReference(double tolerance, double equalShare, int border = cv::BORDER_REPLICATE) {
    const std::vector<mw::KernelBuild>& builds = mw::kernelBuilds();
    const char* scalar = builds.back().name;
    cv::RNG rng(17 + CN + 8 * (int)sizeof(T));
    for (const mw::KernelBuild& build : builds) {
        if (!build.supported) continue;
        SCOPED_TRACE(build.name);
        Agreement agreement;
        for (const cv::Size size : {cv::Size(97, 61), cv::Size(256, 256)}) {
            cv::Mat src(size, CV_MAKETYPE(cv::DataType<T>::depth, CN));
            cv::randu(src, 0, std::is_same<T, uchar>::value ? 256 : 1);
            for (int n = 0; n < 12; ++n) {
                const cv::Matx33d H = randomHomography(rng, size, border);
                for (const int interpolation : {cv::INTER_LINEAR, cv::INTER_CUBIC}) {
                    const cv::Mat dst = warpOn(build.name, src, H, interpolation, border);
                    compareWithReference<T, CN>(src, H, interpolation, border, dst, agreement);
                    const cv::Mat base = warpOn(scalar, src, H, interpolation, border);
                    ASSERT_EQ(0, std::memcmp(dst.data, base.data, dst.total() * dst.elemSize()))
                        << "differs from " << scalar << ": matrix " << n << " interpolation " << interpolation;
                }
            }
        }
        EXPECT_LE(agreement.largest, tolerance) << "cn " << CN;
        EXPECT_GT(agreement.values, 50000) << "cn " << CN;
        EXPECT_GE((double)agreement.equal / agreement.values, equalShare)
            << "cn " << CN << ": " << agreement.equal << " of " << agreement.values;
    }
}

// 8-bit: at most one grey level, and 99% of the values to the bit (99.8% seen).
TEST(TrilinearPaths, EightBitMatchesTheReferenceOnEveryBuild) {
    expectEveryBuildMatchesTheReference<uchar, 1>(1, 0.99);
    expectEveryBuildMatchesTheReference<uchar, 2>(1, 0.99);
    expectEveryBuildMatchesTheReference<uchar, 3>(1, 0.99);
    expectEveryBuildMatchesTheReference<uchar, 4>(1, 0.99);
}

// Float texels in [0, 1): within 1e-4 (1.3e-5 seen), 30% of them to the bit
// (35-47% seen: under BORDER_REPLICATE the kernel shades the pixels past the
// edges too, whose replicated taps are equal, where its lerp a + t (b - a)
// gives a exactly and the reference's (1 - t) a + t b need not; two thirds
// to four fifths inside the source).
TEST(TrilinearPaths, FloatMatchesTheReferenceOnEveryBuild) {
    expectEveryBuildMatchesTheReference<float, 1>(1e-4, 0.3);
    expectEveryBuildMatchesTheReference<float, 2>(1e-4, 0.3);
    expectEveryBuildMatchesTheReference<float, 3>(1e-4, 0.3);
    expectEveryBuildMatchesTheReference<float, 4>(1e-4, 0.3);
}

// Under BORDER_WRAP the kernel moves the centres by whole periods itself and
// shades the whole row in front of the camera (filter_trilinear-inl.h); the
// footprints lie anywhere in ten periods around the source, and half the
// matrices tilt the plane enough to put a horizon across the destination,
// whose unbounded footprints keep the image's mean. There w changes by up to
// 1/32 across a pixel the kernel shades, and its lambda (the Jacobian at the
// centre) leaves the quad's (the mean of its edges) by up to about
// (1/32)^2 / ln 2 = 1.4e-3 of a level: 8-bit values keep the bounds above,
// float ones move by up to 3e-4 (1.8e-4 seen) and a tenth to the bit (17-37%
// seen).
TEST(TrilinearPaths, WrapMatchesTheReferenceOnEveryBuild) {
    expectEveryBuildMatchesTheReference<uchar, 1>(1, 0.99, cv::BORDER_WRAP);
    expectEveryBuildMatchesTheReference<uchar, 3>(1, 0.99, cv::BORDER_WRAP);
    expectEveryBuildMatchesTheReference<float, 1>(3e-4, 0.1, cv::BORDER_WRAP);
    expectEveryBuildMatchesTheReference<float, 4>(3e-4, 0.1, cv::BORDER_WRAP);
}

// Under BORDER_REFLECT and BORDER_REFLECT_101 likewise: the kernel moves the
// centres by the classifier's periods (2 W, 2 W - 2) and reads the levels'
// margins, the mirrored image's levels, past the edges; the bounds are the
// wrap's. (BORDER_REPLICATE, the tests above, moves nothing and reads the
// margins alike.) Two channel counts each, so that a test stays within
// CTest's time limit under emulation.
TEST(TrilinearPaths, ReflectMatchesTheReferenceOnEveryBuild) {
    expectEveryBuildMatchesTheReference<uchar, 1>(1, 0.99, cv::BORDER_REFLECT);
    expectEveryBuildMatchesTheReference<float, 4>(3e-4, 0.1, cv::BORDER_REFLECT);
}

TEST(TrilinearPaths, Reflect101MatchesTheReferenceOnEveryBuild) {
    expectEveryBuildMatchesTheReference<uchar, 3>(1, 0.99, cv::BORDER_REFLECT_101);
    expectEveryBuildMatchesTheReference<float, 1>(3e-4, 0.1, cv::BORDER_REFLECT_101);
}

} // namespace
