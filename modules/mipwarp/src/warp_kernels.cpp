// The kernels' dispatch, compiled once per build by Highway's
// foreach_target.h: this build's RunWarp and probes, each the entry of the
// call's filter (FilterKernels, kernel_entries-inl.h: each filter compiled in
// a file of its own, as the pyramid's row of means is, kernels_pyramid.cpp);
// and, once, the table of the builds and chooseKernels, which picks one.
#include "kernel_targets.hpp"
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "warp_kernels.cpp"
#include <hwy/foreach_target.h>

#include "filter_setup.hpp"
#include "kernel_builds.hpp"
#include "kernel_entries-inl.h"

#include <algorithm>
#include <string>
#include <vector>

MIPWARP_SIMD_BEGIN
namespace {

const FilterKernels& kernelsOf(int filter) {
    switch (filter) {
    case FILTER_TRILINEAR: return kTrilinearKernels;
    case FILTER_EWA: return kEwaKernels;
    default: return kGaussianKernels;
    }
}

} // namespace

//! This build's RunWarp: one dispatch on the filter, then on depth and channels, per call.
void runWarp(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
             const Scalar& borderValue, const FilterSetup& setup) {
    kernelsOf(setup.params.filter).run(pyramid, footprints, dst, borderMode, borderValue, setup);
}

// The tests' probes (kernel_builds.hpp's KernelProbes).
namespace {

//! The filter that KernelProbes::blocksAndRows and KernelProbes::lanes take: FILTER_GAUSSIAN or FILTER_EWA.
const FilterKernels& probedKernels(const FilterSetup& setup) {
    return setup.params.filter == FILTER_EWA ? kEwaKernels : kGaussianKernels;
}

void probeBlocksAndRows(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count,
                        float* blocks, float* rows) {
    probedKernels(setup).blocksAndRows(pyramid, setup, footprints, count, blocks, rows);
}

void probeLanes(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count, float* values,
                float* plains, uchar* done, float* interpolated) {
    probedKernels(setup).lanes(pyramid, setup, footprints, count, values, plains, done, interpolated);
}

int probeLevelsRead(const Mipmap& pyramid, const FootprintSource& footprints, Size dsize, const FilterSetup& setup) {
    return kernelsOf(setup.params.filter).levelsRead(pyramid, footprints, dsize, setup);
}

} // namespace

const KernelProbes kProbes = {HWY_NATIVE_FMA != 0, &probeCoverageRow, &probeBlocksAndRows, &probeLanes,
                               &probeTrilinear, &probeLevelsRead};

MIPWARP_SIMD_END

#if HWY_ONCE
// Compiled once, after every build: the table of the builds, derived from
// Highway's dispatch list, so that no target it compiles goes unlisted.
#include <cstdlib>

namespace cv {
namespace mipwarp {
namespace {

static_assert(!(HWY_TARGETS & HWY_EMU128), "the fallback is HWY_SCALAR under every compiler (HWY_BROKEN_EMU128)");

//! What OpenCV must report for a target's build to run, so that
//! OPENCV_CPU_DISABLE turns builds off: each may use what its target compiles
//! for (hwy/ops/set_macros-inl.h): SSE4 also SSSE3 and SSE4.2, AVX2 also AVX,
//! FMA and F16C (and BMI1/2, which every AVX2 CPU has), AVX3 AVX-512
//! F/BW/DQ/VL, which OpenCV's Skylake-X group holds. NEON is compiled with
//! +crypto too, but the kernels use no AES or PMULL (.ci/arm.sh checks the
//! library's code for them), so CPUs without it (Cortex-A72 in the Raspberry
//! Pi 4) run the build. The only per-target code: a target without a check
//! here fails to compile (kEveryTargetChecked).
struct TargetCheck {
    int64_t target;
    int features[8]; //!< CV_CPU_*, 0 past the last
};
constexpr TargetCheck kTargetChecks[] = {
    {HWY_AVX3,
     {CV_CPU_SSSE3, CV_CPU_SSE4_1, CV_CPU_SSE4_2, CV_CPU_AVX, CV_CPU_AVX2, CV_CPU_FMA3, CV_CPU_FP16,
      CV_CPU_AVX512_SKX}},
    {HWY_AVX2, {CV_CPU_SSSE3, CV_CPU_SSE4_1, CV_CPU_SSE4_2, CV_CPU_AVX, CV_CPU_AVX2, CV_CPU_FMA3, CV_CPU_FP16}},
    {HWY_SSE4, {CV_CPU_SSSE3, CV_CPU_SSE4_1, CV_CPU_SSE4_2}},
    {HWY_NEON, {CV_CPU_NEON}},
};

//! The check of `target`; none for SCALAR, the fallback, which any CPU runs.
constexpr const TargetCheck* checkOf(int64_t target) {
    for (const TargetCheck& c : kTargetChecks)
        if (c.target == target) return &c;
    return nullptr;
}

// Each compiled build's entries, as Highway's own dispatch tables hold them
// (hwy/targets.h): entry i for target bit HWY_HIGHEST_TARGET_BIT + 1 -
// HWY_MAX_DYNAMIC_TARGETS + i, best first, nullptr where not compiled, then
// the fallback (SCALAR, or the static target again where no SCALAR is compiled).
constexpr RunWarp kRunWarps[] = {HWY_CHOOSE_TARGET_LIST(runWarp), HWY_CHOOSE_FALLBACK(runWarp)};
constexpr ReduceRow kReduceRows[] = {HWY_CHOOSE_TARGET_LIST(reduceRow), HWY_CHOOSE_FALLBACK(reduceRow)};
constexpr const KernelProbes* kProbeTable[] = {HWY_CHOOSE_TARGET_LIST(kProbes), HWY_CHOOSE_FALLBACK(kProbes)};
constexpr int kListed = HWY_MAX_DYNAMIC_TARGETS;
constexpr int64_t kFallback = HWY_TARGETS & HWY_SCALAR; //!< 0 where the static target is in the list

constexpr int64_t targetOf(int i) {
    return i < kListed ? 1LL << (HWY_HIGHEST_TARGET_BIT + 1 - kListed + i) : kFallback;
}

constexpr bool listed(int i) { return (i < kListed || kFallback) && kRunWarps[i] != nullptr; }

constexpr int64_t listedTargets() {
    int64_t targets = 0;
    for (int i = 0; i <= kListed; ++i)
        if (listed(i)) targets |= targetOf(i);
    return targets;
}
static_assert(listedTargets() == HWY_TARGETS, "a target Highway compiles that the table of builds misses");

constexpr bool everyTargetChecked() {
    for (int i = 0; i <= kListed; ++i)
        if (listed(i) && targetOf(i) != HWY_SCALAR && !checkOf(targetOf(i))) return false;
    return true;
}
static_assert(everyTargetChecked(),
              "a compiled target without its CPU check: add it to kTargetChecks, or to HWY_DISABLED_TARGETS");

bool runsTarget(int64_t target) {
    if (target == HWY_SCALAR) return true;
    for (const int f : checkOf(target)->features)
        if (f && !checkHardwareSupport(f)) return false;
    return true;
}

std::vector<KernelBuild> compiledBuilds() {
    std::vector<KernelBuild> builds;
    for (int i = 0; i <= kListed; ++i)
        if (listed(i))
            builds.push_back(
                KernelBuild{hwy::TargetName(targetOf(i)), kRunWarps[i], kReduceRows[i], runsTarget(targetOf(i)),
                            kProbeTable[i]});
    return builds;
}

} // namespace

const std::vector<KernelBuild>& kernelBuilds() {
    static const std::vector<KernelBuild> builds = compiledBuilds();
    return builds;
}

namespace {

//! MIPWARP_KERNELS as the process started (a warp never reads the
//! environment, which another thread may be changing).
const std::string& environmentCap() {
    static const std::string cap = [] {
        const char* name = std::getenv("MIPWARP_KERNELS");
        return std::string(name ? name : "");
    }();
    return cap;
}

//! The cap forced on this thread, where `forced`.
thread_local std::string threadCap;
thread_local bool forced = false;

//! MIPWARP_FILTER=EXACT as the process started, and the exact filter asked on this thread.
bool environmentAsksExact() {
    static const bool asked = [] {
        const char* name = std::getenv("MIPWARP_FILTER");
        return name && toUpperCase(name) == "EXACT";
    }();
    return asked;
}
thread_local bool exactOnThisThread = false;

} // namespace

bool exactFilterAsked() { return exactOnThisThread || environmentAsksExact(); }

void askExactFilterOnThisThread(bool asked) { exactOnThisThread = asked; }

void capKernelsOnThisThread(const char* name) {
    forced = name != nullptr;
    threadCap = name ? name : "";
}

KernelBuild chooseKernels() {
    const std::vector<KernelBuild>& builds = kernelBuilds();
    // MIPWARP_KERNELS=<name> (tests, benchmarks): that build or, where the
    // CPU does not run it, the best below it; a name of no build is an error,
    // not a silent fallback.
    const std::string& cap = forced ? threadCap : environmentCap();
    auto from = builds.begin();
    if (!cap.empty()) {
        const std::string name = toUpperCase(cap);
        from = std::find_if(builds.begin(), builds.end(), [&](const KernelBuild& b) { return name == b.name; });
        if (from == builds.end()) {
            std::string names;
            for (const KernelBuild& b : builds) names += std::string(names.empty() ? "" : ", ") + b.name;
            CV_Error(Error::StsBadArg, format("MIPWARP_KERNELS=%s names no build of the kernels; the builds: %s",
                                              cap.c_str(), names.c_str()));
        }
    }
    for (auto b = from; b != builds.end(); ++b)
        if (b->supported) return *b;
    return builds.back();
}

} // namespace mipwarp
} // namespace cv
#endif
