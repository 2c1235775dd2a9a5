// The optimised paths against scalar references written out here, the plain
// loops that the library's fast code must reproduce.
#include <gtest/gtest.h>
#include <opencv2/mipwarp.hpp>

namespace mw = cv::mipwarp;

namespace {

// Level k+1 from level k, texel by texel: children weighted by the level-0
// area they cover; four equal children give their plain mean, rounded half up
// for integer types.
template <typename T>
cv::Mat referenceDownsample(const cv::Mat& src, int span, cv::Size full) {
    const int cn = src.channels();
    cv::Mat dst((src.rows + 1) / 2, (src.cols + 1) / 2, src.type());
    const auto coverage = [&](int j, int n) { return std::min(span, n - j * span); };
    for (int y = 0; y < dst.rows; ++y)
        for (int x = 0; x < dst.cols; ++x) {
            const int x0 = 2 * x, x1 = std::min(2 * x + 1, src.cols - 1);
            const int y0 = 2 * y, y1 = std::min(2 * y + 1, src.rows - 1);
            const double wx0 = coverage(x0, full.width), wx1 = x1 != x0 ? coverage(x1, full.width) : 0.0;
            const double wy0 = coverage(y0, full.height), wy1 = y1 != y0 ? coverage(y1, full.height) : 0.0;
            const bool equal = wx0 == wx1 && wy0 == wy1;
            for (int c = 0; c < cn; ++c) {
                const double a = src.ptr<T>(y0)[x0 * cn + c], b = src.ptr<T>(y0)[x1 * cn + c];
                const double d = src.ptr<T>(y1)[x0 * cn + c], e = src.ptr<T>(y1)[x1 * cn + c];
                T& out = dst.ptr<T>(y)[x * cn + c];
                if (equal && std::is_integral<T>::value) out = (T)(((int)(a + b + d + e) + 2) >> 2);
                else if (equal) out = (T)((a + b + d + e) * 0.25);
                else out = cv::saturate_cast<T>((wy0 * (wx0 * a + wx1 * b) + wy1 * (wx0 * d + wx1 * e)) /
                                                ((wx0 + wx1) * (wy0 + wy1)));
            }
        }
    return dst;
}

cv::Mat referenceLevel(const cv::Mat& below, int depth, int span, cv::Size full) {
    switch (depth) {
    case CV_8U: return referenceDownsample<uchar>(below, span, full);
    case CV_16U: return referenceDownsample<ushort>(below, span, full);
    case CV_32F: return referenceDownsample<float>(below, span, full);
    default: return referenceDownsample<double>(below, span, full);
    }
}

TEST(FastPaths, MipmapMatchesTheScalarReference) {
    // Sizes with odd sides at several levels, and an image one pixel high.
    const cv::Size sizes[] = {{64, 48}, {97, 61}, {1, 37}, {255, 2}, {130, 7}};
    for (const int depth : {CV_8U, CV_16U, CV_32F, CV_64F})
        for (int cn = 1; cn <= 4; ++cn)
            for (const cv::Size size : sizes) {
                cv::Mat src(size, CV_MAKETYPE(depth, cn));
                cv::randu(src, 0, depth == CV_16U ? 65535 : 255);
                const mw::Mipmap pyramid(src);
                cv::Mat expected = src;
                for (int k = 1, span = 1; k < pyramid.levels(); ++k, span *= 2) {
                    expected = referenceLevel(expected, depth, span, size);
                    // Floats may differ in the last place, with the summation order.
                    const double tolerance = depth == CV_32F ? 1e-4 : depth == CV_64F ? 1e-10 : 0.0;
                    EXPECT_LE(cv::norm(pyramid.level(k), expected, cv::NORM_INF), tolerance)
                        << "depth " << depth << " cn " << cn << " size " << size << " level " << k;
                }
            }
}

} // namespace

namespace {

// Channels never mix, and every weight depends on the footprint alone, so a
// multi-channel warp is its channels warped one by one, to the bit. The
// one-channel warps take the scalar loops; the 3- and 4-channel 8-bit ones
// take the vector kernels that hold a texel's channels in one register.
// 8-bit only: a float pyramid's levels may differ in the last place between
// channel counts (cv::resize sums them in another order).
TEST(FastPaths, ChannelsWarpAsSingleChannelImages) {
    const cv::Matx33d H(1.7, 0.3, -8, -0.2, 2.9, 4, 0.0004, 0.006, 1); // magnified at the top, shrunk below
    for (const int type : {CV_8UC3, CV_8UC4})
        for (const int filter : {mw::FILTER_GAUSSIAN, mw::FILTER_TRILINEAR, mw::FILTER_EWA})
            for (const int interpolation : {cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4})
                for (const int border : {cv::BORDER_REPLICATE, cv::BORDER_CONSTANT}) {
                    cv::Mat src(90, 130, type);
                    cv::randu(src, 0, 255);
                    const cv::Scalar borderValue(30, 60, 90, 120);
                    mw::WarpParams p;
                    p.filter = filter;
                    const int flags = interpolation | cv::WARP_INVERSE_MAP;
                    cv::Mat whole;
                    mw::warpPerspective(src, whole, H, cv::Size(70, 50), flags, border, borderValue, p);
                    std::vector<cv::Mat> planes, warped(src.channels());
                    cv::split(src, planes);
                    for (int c = 0; c < src.channels(); ++c)
                        mw::warpPerspective(planes[c], warped[c], H, cv::Size(70, 50), flags, border,
                                            cv::Scalar(borderValue[c]), p);
                    cv::Mat merged;
                    cv::merge(warped, merged);
                    EXPECT_EQ(cv::norm(whole, merged, cv::NORM_INF), 0)
                        << "type " << type << " filter " << filter << " interpolation " << interpolation
                        << " border " << border;
                }
}

} // namespace

// The vector row kernel of FILTER_GAUSSIAN's tent cover against the reference
// kernel, texel by texel, on random quads, on every build this CPU runs
// (through its probes: kernel_builds.hpp): the same weights to the bit where
// the build does not fuse multiply-adds, within their roundings where it does.
#include "kernel_builds.hpp"
#include "weights.hpp"

#include <iostream>
#include <vector>

namespace {

TEST(FastPaths, CoverageRowWeightsMatchTheReferenceKernel) {
    for (const mw::KernelBuild& build : mw::kernelBuilds()) {
        if (!build.supported) continue;
        SCOPED_TRACE(build.name);
        // A fused multiply-add rounds once where slab() rounds twice: a few
        // float ulps of the weights (in [0, 1]; measured: 1.2e-7 on AVX2 and AVX3).
        const float tolerance = build.probes->fusesMultiplyAdd ? 1e-6f : 0.0f;
        cv::RNG rng(5);
        const mw::WeightTable profiles[] = {mw::WeightTable::exponential(0.0f), mw::WeightTable::exponential(2.0f)};
        int rows = 0;
        float largest = 0;
        for (int n = 0; n < 3000; ++n) {
            // A parallelogram under a little perspective: J maps the pixel's square.
            const glm::vec2 centre(rng.uniform(-40.f, 40.f), rng.uniform(-40.f, 40.f));
            const glm::mat2 J(rng.uniform(-9.f, 9.f), rng.uniform(-9.f, 9.f), rng.uniform(-9.f, 9.f),
                              rng.uniform(-9.f, 9.f));
            mw::Quad q;
            q.centre = centre;
            const glm::vec2 corners[4] = {{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}};
            for (int i = 0; i < 4; ++i)
                q.p[i] = centre + J * corners[i] * (1.0f + rng.uniform(-0.2f, 0.2f));
            for (const auto& profile : profiles)
                for (int stride = 1; stride <= 3; ++stride) {
                    const int count = rng.uniform(1, 40), u0 = cvFloor(centre.x) - rng.uniform(0, 20);
                    const float v = (float)(cvFloor(centre.y) + rng.uniform(-6, 7));
                    float fast[64], reference[64]; // room for count rounded up to any build's vector
                    if (!build.probes->coverageRow(q, v, u0, stride, count, profile, fast, reference)) continue;
                    for (int t = 0; t < count; ++t) {
                        ASSERT_NEAR(fast[t], reference[t], tolerance) << "quad " << n << " texel " << t;
                        largest = std::max(largest, std::abs(fast[t] - reference[t]));
                    }
                    ++rows;
                }
        }
        EXPECT_GT(rows, 10000);
        std::cout << build.name << ": " << rows << " rows, largest difference " << largest << "\n";
    }
}

} // namespace

// FILTER_GAUSSIAN's block kernel, taken by footprints inside their level,
// against the general row scan on the same footprints, on every build this
// CPU runs: the same texels and weights, summed in another order, so equal to
// float rounding.
#include "random_footprints.hpp"

namespace {

template <typename T, int CN>
void expectBlocksMatchRows(float alpha) {
    cv::Mat src(97, 131, CV_MAKETYPE(cv::DataType<T>::depth, CN));
    cv::randu(src, 0, 255);
    const mw::Mipmap pyramid(src);
    mw::WarpParams params;
    params.alpha = alpha;
    const mw::FilterSetup setup(params, cv::INTER_LINEAR);
    cv::RNG rng(11);
    // Reordering a float sum of n terms moves it by at most about n eps:
    // n is under the texel budget, 4M + 8 maxSide + 9 = 393 at M = 32, so
    // 393 * 6e-8 = 2.4e-5 of full scale (measured: 5e-7).
    const std::vector<mw::Quad> footprints = mipwarp_test::randomFootprints(rng, 4000, 0.2f);
    for (const auto& build : mipwarp_test::blocksAgainstRows(pyramid, setup, footprints))
        EXPECT_LE(build.second, 3e-5f * 255) << build.first << " CN " << CN << " alpha " << alpha;
}

TEST(FastPaths, GaussianBlocksMatchTheRowScan) {
    for (const float alpha : {0.0f, 2.0f}) {
        expectBlocksMatchRows<uchar, 1>(alpha);
        expectBlocksMatchRows<uchar, 2>(alpha);
        expectBlocksMatchRows<uchar, 3>(alpha);
        expectBlocksMatchRows<uchar, 4>(alpha);
        expectBlocksMatchRows<ushort, 1>(alpha);
        expectBlocksMatchRows<float, 1>(alpha);
        expectBlocksMatchRows<float, 3>(alpha);
    }
}

// FILTER_GAUSSIAN's pixels taken together (lanes = pixels, 8-bit images,
// pixel_lanes-inl.h) against the row scan, on every build this CPU runs: the
// same texels and weights in another order of the sums; the hand-over's bilinear value to the bit, and
// its blend of the two in the band.
template <int CN>
void expectLanesMatchRows(float alpha, int filter = mw::FILTER_GAUSSIAN) {
    cv::Mat src(97, 131, CV_8UC(CN));
    cv::randu(src, 0, 255);
    const mw::Mipmap pyramid(src);
    mw::WarpParams params;
    params.alpha = alpha;
    params.filter = filter;
    const mw::FilterSetup setup(params, cv::INTER_LINEAR);
    cv::RNG rng(12);
    // In order of area, as a row's neighbours, so that most runs of them read one level.
    std::vector<mw::Quad> footprints = mipwarp_test::randomFootprints(rng, 4000, 0.2f);
    const auto area = [](const mw::Quad& q) { return glm::abs(glm::determinant(glm::mat2(q.p[2] - q.p[0], q.p[3] - q.p[1]))); };
    std::sort(footprints.begin(), footprints.end(), [&](const mw::Quad& a, const mw::Quad& b) { return area(a) < area(b); });
    const int n = (int)footprints.size();
    std::vector<float> values(n * CN), plains(n * CN), interpolated(n * CN), blocks(n * CN), rows(n * CN);
    std::vector<uchar> done(n);
    for (const mw::KernelBuild& build : mw::kernelBuilds()) {
        if (!build.supported) continue;
        build.probes->lanes(pyramid, setup, footprints.data(), n, values.data(), plains.data(), done.data(),
                            interpolated.data());
        build.probes->blocksAndRows(pyramid, setup, footprints.data(), n, blocks.data(), rows.data());
        int filtered = 0, handedOver = 0;
        float largest = 0;
        for (int i = 0; i < n; ++i) {
            if (done[i] & 1) {
                ++filtered;
                // The hand-over's blend in the band (WarpRows::shade), where done says it is in (4).
                const float side = std::sqrt(area(footprints[i]) / 2), t = (side - 1.0f) / 0.25f;
                const bool blended = (done[i] & 4) && side < 1.25f;
                for (int c = 0; c < CN; ++c) {
                    const float plain = interpolated[i * CN + c], filter = rows[i * CN + c];
                    const float expected = blended ? plain + t * (filter - plain) : filter;
                    largest = std::max(largest, std::abs(values[i * CN + c] - expected));
                }
            }
            if (done[i] & 2) {
                ++handedOver;
                for (int c = 0; c < CN; ++c)
                    ASSERT_EQ(plains[i * CN + c], interpolated[i * CN + c]) << build.name << " footprint " << i;
            }
        }
        EXPECT_LE(largest, 3e-5f * 255) << build.name << " CN " << CN << " alpha " << alpha << " filter " << filter;
        // About half the footprints hold 1 to 36 texels inside the image; the
        // hand-over band (1 to 1.5625 texels) a few percent.
        EXPECT_GE(filtered, n / 4) << build.name << " CN " << CN;
        EXPECT_GE(handedOver, n / 100) << build.name << " CN " << CN;
    }
}

TEST(FastPaths, GaussianLanesMatchTheRowScan) {
    for (const float alpha : {0.0f, 2.0f}) {
        expectLanesMatchRows<1>(alpha);
        expectLanesMatchRows<2>(alpha);
        expectLanesMatchRows<3>(alpha);
        expectLanesMatchRows<4>(alpha);
    }
}

// FILTER_EWA's lanes likewise: the same spans and weights exp(-2 Q) as its row scan.
TEST(FastPaths, EwaLanesMatchTheRowScan) {
    expectLanesMatchRows<1>(0.0f, mw::FILTER_EWA);
    expectLanesMatchRows<2>(0.0f, mw::FILTER_EWA);
    expectLanesMatchRows<3>(0.0f, mw::FILTER_EWA);
    expectLanesMatchRows<4>(0.0f, mw::FILTER_EWA);
}

} // namespace

// HomographyFootprints stores the footprints of a row's interior run without
// classifying them; classifying every pixel, as the other pixels are, must
// give the same status and the same quad under every border mode.
#include "homography_footprints.hpp"

namespace {

TEST(FastPaths, HomographyInteriorRunIsWhatTheClassifierSays) {
    cv::RNG rng(11);
    const cv::Size src(60, 40), dst(80, 60);
    const auto close = [](glm::vec2 a, glm::vec2 b) {
        return std::abs(a.x - b.x) <= 1e-5f * std::max(1.f, std::abs(a.x)) &&
               std::abs(a.y - b.y) <= 1e-5f * std::max(1.f, std::abs(a.y));
    };
    long interior = 0, others = 0;
    for (int n = 0; n < 200; ++n) {
        // Shrinks and zooms, part of the destination off the source, and a
        // line at infinity that may cross the destination.
        const cv::Matx33d H(rng.uniform(0.3, 2.0), rng.uniform(-0.5, 0.5), rng.uniform(-30.0, 30.0),
                            rng.uniform(-0.5, 0.5), rng.uniform(0.3, 2.0), rng.uniform(-30.0, 30.0),
                            rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), 1.0);
        const auto project = [&](double X, double Y) {
            const cv::Vec3d h = H * cv::Vec3d(X, Y, 1);
            return std::make_pair(glm::dvec2(h[0] / h[2], h[1] / h[2]), h[2] > 0);
        };
        for (const int border : {cv::BORDER_CONSTANT, cv::BORDER_REPLICATE, cv::BORDER_REFLECT,
                                 cv::BORDER_REFLECT_101, cv::BORDER_WRAP, cv::BORDER_TRANSPARENT}) {
            const mw::HomographyFootprints footprints(H, src, border);
            const mw::FootprintClassifier classifier(src, border);
            std::vector<mw::Quad> quads(dst.width);
            std::vector<uchar> status(dst.width);
            for (int y = 0; y < dst.height; ++y) {
                footprints.row(y, cv::Range(0, dst.width), quads.data(), status.data());
                const cv::Range run = footprints.projectiveRun(y, cv::Range(0, dst.width)).xs;
                interior += run.size();
                others += dst.width - run.size();
                for (int x = 0; x < dst.width; ++x) {
                    const auto c = project(x, y);
                    if (!c.second) continue; // behind the camera: never interior
                    const std::pair<glm::dvec2, bool> p[4] = {project(x - 0.5, y - 0.5), project(x + 0.5, y - 0.5),
                                                              project(x + 0.5, y + 0.5), project(x - 0.5, y + 0.5)};
                    const glm::dvec2 corners[4] = {p[0].first, p[1].first, p[2].first, p[3].first};
                    mw::Quad q;
                    const uchar expected = classifier.classify(
                        c.first, corners, p[0].second && p[1].second && p[2].second && p[3].second, q);
                    ASSERT_EQ(status[x], expected) << "matrix " << n << " border " << border << " pixel " << x;
                    if (expected != mw::FOOTPRINT_FILTER) continue;
                    ASSERT_TRUE(close(quads[x].centre, q.centre)) << "matrix " << n << " pixel " << x << "," << y;
                    for (int i = 0; i < 4; ++i) ASSERT_TRUE(close(quads[x].p[i], q.p[i])) << "corner " << i;
                }
            }
        }
    }
    EXPECT_GT(interior, 100000);
    EXPECT_GT(others, 100000);
}

} // namespace
