// Every kernels' build this CPU runs (kernelBuilds(): AVX3, AVX2, SSE4, the
// scalar one), forced in turn through MIPWARP_KERNELS, against the scalar
// build: the same texels and weights, summed in another order and, where a
// build fuses a multiply and an add, rounded once instead of twice, so equal
// within the reordering bound.
#include "test_util.hpp"

#include "forced_kernels.hpp"

#include <cstdlib>
#include <iterator>
#include <string>

namespace mw = cv::mipwarp;
using namespace mipwarp_test;

namespace {

const mw::KernelBuild& scalarBuild() { return mw::kernelBuilds().back(); }

//! How many builds this CPU runs, the fallback included.
int supportedBuilds() {
    int n = 0;
    for (const mw::KernelBuild& b : mw::kernelBuilds()) n += b.supported;
    return n;
}

TEST(KernelPaths, TheFallbackIsScalarUnderEveryCompiler) {
    // Highway's SCALAR, not EMU128 (warp_kernels.cpp): the build the golden
    // record and the tests take as the reference.
#if defined(__x86_64__) || defined(_M_X64)
    EXPECT_STREQ(scalarBuild().name, "SCALAR");
#endif
    EXPECT_FALSE(scalarBuild().probes->fusesMultiplyAdd);
}

TEST(KernelPaths, AnUnknownBuildNameIsAnErrorThatListsTheBuilds) {
    const mipwarp_test::ForcedKernels forced("AVX9");
    // A float image: the kernels render it (an 8-bit identity would be OpenCV's own warp).
    const cv::Mat src(16, 16, CV_32FC1, cv::Scalar(7));
    cv::Mat dst;
    try {
        mw::warpPerspective(src, dst, cv::Matx33d::eye(), src.size());
        FAIL() << "MIPWARP_KERNELS=AVX9 gave no error";
    } catch (const cv::Exception& e) {
        EXPECT_NE(e.err.find("MIPWARP_KERNELS=AVX9"), std::string::npos) << e.err;
        for (const mw::KernelBuild& b : mw::kernelBuilds())
            EXPECT_NE(e.err.find(b.name), std::string::npos) << b.name << " not in: " << e.err;
    }
}

TEST(KernelPaths, EachSupportedBuildCanBeForced) {
    ASSERT_TRUE(scalarBuild().supported) << "the last build runs on any CPU";
    for (const mw::KernelBuild& b : mw::kernelBuilds()) {
        if (!b.supported) continue;
        const mipwarp_test::ForcedKernels forced(b.name);
        EXPECT_STREQ(mw::chooseKernels().name, b.name);
    }
}

//! Destination-to-source maps whose footprints span the regimes the kernels
//! take: magnification and the hand-over, the small footprints of a 1.25-4x
//! shrink at level 0, and a ground plane up to footprints read levels up.
std::vector<cv::Matx33d> footprintRegimes() {
    std::vector<cv::Matx33d> maps;
    for (const double s : {0.8, 1.3, 2.2, 3.7}) {
        const double c = std::cos(0.3) * s, n = std::sin(0.3) * s;
        maps.push_back(cv::Matx33d(c, -n, 7.3, n, c, 3.1, 0.0002, -0.0003, 1));
    }
    maps.push_back(groundPlane(cv::Size(96, 64), 40, 25, 80).inv());
    return maps;
}

// Reordering a float sum of n terms moves it by at most about n eps of its
// largest term: n is under the texel budget, 4M + 8 maxSide + 9 = 393 at
// M = 32, so 393 * 6e-8 = 2.4e-5 of full scale; 8-bit and 16-bit outputs
// may then round to the next level.
double reorderingBound(int depth) {
    return depth == CV_32F ? 3e-5 : 1.0;
}

TEST(KernelPaths, EveryBuildMatchesTheScalarBuildWithinTheReorderingBound) {
    const int types[] = {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_32FC1, CV_32FC3};
    const std::vector<cv::Matx33d> maps = footprintRegimes();
    int compared = 0;
    for (const int type : types) {
        const cv::Mat src = randomImage(cv::Size(150, 110), type, 7);
        for (const int filter : kFilters)
            for (const float alpha : {0.0f, 2.0f})
                for (const int border : {cv::BORDER_REPLICATE, cv::BORDER_CONSTANT})
                    for (size_t m = 0; m < maps.size(); ++m) {
                        mw::WarpParams p = withFilter(filter);
                        p.alpha = alpha;
                        const auto warp = [&](const char* build) {
                            const mipwarp_test::ForcedKernels forced(build);
                            cv::Mat dst;
                            mw::warpPerspective(src, dst, maps[m], cv::Size(96, 64),
                                                cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, border, cv::Scalar::all(0.3),
                                                p);
                            return dst;
                        };
                        const cv::Mat reference = warp(scalarBuild().name);
                        for (const mw::KernelBuild& b : mw::kernelBuilds()) {
                            if (!b.supported || &b == &scalarBuild()) continue;
                            EXPECT_LE(maxDiff(warp(b.name), reference), reorderingBound(CV_MAT_DEPTH(type)))
                                << "build " << b.name << " type " << type << " filter " << filter << " alpha "
                                << alpha << " border " << border << " map " << m;
                            ++compared;
                        }
                    }
    }
    std::cout << "compared " << compared << " warps against the " << scalarBuild().name << " build\n";
    // Every build but the fallback, on every warp: none compared where this
    // CPU runs more than the fallback is a broken test, not a pass.
    const int warps = (int)(std::size(types) * std::size(kFilters) * 2 * 2 * maps.size());
    EXPECT_EQ(compared, (supportedBuilds() - 1) * warps);
    if (supportedBuilds() == 1) GTEST_SKIP() << "this CPU runs only the fallback build: nothing to compare";
}

} // namespace
