// mipwarp_micro: Google Benchmark's timing of what a call costs apart from its
// pixels (a warp of a few pixels, one-shot and from a prebuilt Mipmap, beside
// cv::warpPerspective's), the pyramid beside cv::buildPyramid (a pyrDown
// chain), and one warp of the augmentation workload (c) per iteration, one
// thread. mipwarp_bench and run_perf.py time the workloads' ratios in one
// process; this program is for quick before/after checks of one of them:
//
//   build/bench/mipwarp_micro --benchmark_filter=Augment --benchmark_repetitions=5
#include <opencv2/mipwarp.hpp>

#include <opencv2/core/utility.hpp>

#include <benchmark/benchmark.h>

#include "workloads.hpp"

namespace mw = cv::mipwarp;

namespace {

//! The methods of the targets table, by index, for the benchmarks' arguments.
enum Method { CV_LINEAR, CV_CUBIC, CV_LANCZOS4, MW_GAUSS32, MW_GAUSS16, MW_TRILINEAR, MW_EWA, METHODS };
const char* const kMethodNames[METHODS] = {"cv_linear", "cv_cubic", "cv_lanczos4", "mw_gauss32",
                                           "mw_gauss16", "mw_trilinear", "mw_ewa"};

const int kInterpolation[] = {cv::INTER_LINEAR, cv::INTER_CUBIC, cv::INTER_LANCZOS4};

mw::WarpParams paramsOf(Method m) {
    mw::WarpParams p;
    p.filter = m == MW_TRILINEAR ? mw::FILTER_TRILINEAR : m == MW_EWA ? mw::FILTER_EWA : mw::FILTER_GAUSSIAN;
    p.texels = m == MW_GAUSS16 ? 16 : 32;
    return p;
}

const cv::Mat& imageOf(const cv::Mat& m) { return m; }
const cv::Mat& imageOf(const mw::Mipmap& m) { return m.level(0); }

//! Method m from `src`, an image (mipwarp's one-shot call) or a Mipmap.
template <class Src>
void warpWith(Method m, const Src& src, cv::Mat& dst, const cv::Matx33d& H, cv::Size size) {
    if (m <= CV_LANCZOS4)
        return cv::warpPerspective(imageOf(src), dst, H, size, kInterpolation[m] | cv::WARP_INVERSE_MAP,
                                   cv::BORDER_REPLICATE);
    mw::warpPerspective(src, dst, H, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE, {},
                        paramsOf(m));
}

//! One warp of workload (t), an 8x8 8UC3 source to 4x4, from a `Source`
//! made of the image: the image itself (the fixed cost of a call), or a Mipmap
//! built beforehand (the call without the pyramid).
template <class Source>
void tinyCall(benchmark::State& state) {
    cv::setNumThreads(1);
    const Method m = (Method)state.range(0);
    const bench::Workload w = bench::workload('t', 0);
    const Source source(bench::makeTexture(w.texture, CV_8UC3));
    cv::Mat dst;
    for (auto _ : state) warpWith(m, source, dst, w.H[0], w.dst);
    state.SetLabel(kMethodNames[m]);
}
void BM_TinyCall(benchmark::State& state) { tinyCall<cv::Mat>(state); }
BENCHMARK(BM_TinyCall)->DenseRange(CV_LINEAR, MW_EWA);
void BM_TinyCallPrebuilt(benchmark::State& state) { tinyCall<mw::Mipmap>(state); }
BENCHMARK(BM_TinyCallPrebuilt)->DenseRange(MW_GAUSS32, MW_EWA);

//! The pyramid of an n x n 8UC3 image, down to 1x1.
void BM_Mipmap(benchmark::State& state) {
    cv::setNumThreads(1);
    const cv::Mat tex = bench::makeTexture((int)state.range(0), CV_8UC3);
    for (auto _ : state) benchmark::DoNotOptimize(mw::Mipmap(tex).levels());
}
BENCHMARK(BM_Mipmap)->Arg(bench::kAugmentTexture)->Arg(4096)->Unit(benchmark::kMicrosecond);

//! cv::buildPyramid to the same depth, its level buffers reused across calls.
void BM_BuildPyramid(benchmark::State& state) {
    cv::setNumThreads(1);
    const cv::Mat tex = bench::makeTexture((int)state.range(0), CV_8UC3);
    const int depth = mw::Mipmap(tex).levels() - 1;
    std::vector<cv::Mat> levels;
    for (auto _ : state) cv::buildPyramid(tex, levels, depth);
}
BENCHMARK(BM_BuildPyramid)->Arg(bench::kAugmentTexture)->Arg(4096)->Unit(benchmark::kMicrosecond);

//! One warp of workload (c) per iteration, cycling through its matrices, one-shot.
void BM_Augment(benchmark::State& state) {
    cv::setNumThreads(1);
    const Method m = (Method)state.range(0);
    static const bench::Workload w = bench::workload('c', 0);
    const cv::Mat tex = bench::makeTexture(w.texture, state.range(1) ? CV_32FC1 : CV_8UC3);
    cv::Mat dst;
    size_t i = 0;
    for (auto _ : state) warpWith(m, tex, dst, w.H[i++ % w.H.size()], w.dst);
    state.SetLabel(std::string(kMethodNames[m]) + (state.range(1) ? " 32FC1" : " 8UC3"));
}
BENCHMARK(BM_Augment)
    ->ArgsProduct({benchmark::CreateDenseRange(CV_LINEAR, MW_EWA, 1), {0}})
    ->Args({CV_LINEAR, 1})
    ->Args({MW_TRILINEAR, 1})
    ->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
