// The kernels' builds, this file compiled once per instruction set by
// Highway's foreach_target.h (simd_build.hpp): the row driver shared by every
// filter (a filter's row kernel where it offers one, then per pixel its
// status, the hand-over between interpolation and footprint filtering, and
// the saturating store), instantiated for every type, channel count and
// filter, the pyramid's row of 2x2 means (pyramid_reduce-inl.h, for
// mipmap.cpp), and the tests' probes into the kernels; and, once, the table
// of the builds and chooseKernels, which picks one.

// The builds: what Highway compiles (HWY_TARGETS), less SSSE3 (SSE4's twin)
// and AVX3_DL; on x86-64 SCALAR, SSE4, AVX2 and AVX3 (AVX-512 F/BW/DQ/VL), on
// aarch64 SCALAR and NEON. Every attainable target, the compiler's baseline
// included: SCALAR is the reference build on aarch64 too, where Highway's
// default would compile NEON (the baseline) alone. The SVE targets stay off:
// OpenCV 4.6 has no CV_CPU_* feature for SVE to check (kTargetChecks below),
// and SVE's vectors are sizeless, which the kernels' structs and arrays of
// vectors cannot hold (GCC 12: "member variables cannot have SVE type").
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL | HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128)
#endif
#ifndef HWY_COMPILE_ALL_ATTAINABLE
#define HWY_COMPILE_ALL_ATTAINABLE
#endif
// One fallback under every compiler: HWY_SCALAR, one lane. Highway 1.0.3
// makes it the fallback under GCC before 12.3 (Debian 12's 12.2), whose
// EMU128 is miscompiled (GCC bug 106322), and EMU128 under clang (.ci/fuzz.sh);
// SCALAR under both keeps one reference build, the one the golden record and
// the tests' oracles name, where EMU128 under GCC 12.2 is no choice.
#ifndef HWY_BROKEN_EMU128
#define HWY_BROKEN_EMU128 1
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "warp_kernels.cpp"
#include <hwy/foreach_target.h>

#include "kernel_builds.hpp"

#include "filter_ewa-inl.h"
#include "filter_gaussian-inl.h"
#include "filter_trilinear-inl.h"
#include "pyramid_reduce-inl.h"

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

MIPWARP_SIMD_BEGIN
namespace {

//! The rows of `dst` under filter Filter<T, CN>, which offers apply(quad,
//! out), shadeRun(footprints, y, xs, out) returning the run of xs it shaded
//! itself, and kHandover (whether magnified pixels are handed to interpolation here).
template <typename T, int CN, template <typename, int> class Filter>
class WarpRows : public ParallelLoopBody {
public:
    using WT = WorkType<T>;
    using R = WT; //!< the geometry's precision

    WarpRows(const Texture<T, CN>& tex, const FilterSetup& setup, const FootprintSource& footprints, Mat& dst)
        : tex_(tex), filter_(tex, setup), setup_(setup), footprints_(footprints), dst_(dst) {}

    void operator()(const Range& rows) const override {
        std::vector<Quad_<R>> quads(dst_.cols);
        std::vector<uchar> status(dst_.cols);
        Filtered filtered{std::vector<WT>((size_t)dst_.cols * CN), std::vector<WT>((size_t)dst_.cols * CN),
                          std::vector<uchar>(dst_.cols)};
        const Rect& interpolated = setup_.interpolated;
        for (int y = rows.start; y < rows.end; ++y) {
            T* out = dst_.ptr<T>(y);
            // Pixels that only take the border, found in closed form, filled.
            const SourceRun near = footprints_.nearSource(y, Range(0, dst_.cols));
            fill(Range(0, near.xs.start), near.outside, out);
            fill(Range(near.xs.end, dst_.cols), near.outside, out);
            // OpenCV's interpolation already fills the pixels that hold at
            // most a texel in closed form; the rest, in the region, may too.
            const Range kept = y >= interpolated.y && y < interpolated.y + interpolated.height
                                   ? Range(std::max(interpolated.x, near.xs.start),
                                           std::min(interpolated.x + interpolated.width, near.xs.end))
                                   : Range(0, 0);
            // (Where the region and the pixels near the source do not meet,
            // kept is reversed: none.)
            const Range magnified =
                kept.size() <= 0 ? Range(near.xs.start, near.xs.start) : footprints_.atMostOneTexel(y, kept);
            shadeRow(y, Range(near.xs.start, magnified.start), kept, quads.data(), status.data(), filtered, out);
            shadeRow(y, Range(magnified.end, near.xs.end), kept, quads.data(), status.data(), filtered, out);
        }
    }

private:
    //! What the filter computed of a row's pixels together (FilterHooks::filterRun).
    struct Filtered {
        std::vector<WT> values, plains;
        std::vector<uchar> done;
    };

    //! Pixels xs of a row that all have status `outside`: the border value, or left as they are.
    void fill(Range xs, uchar outside, T* out) const {
        if (outside != FOOTPRINT_BORDER) return;
        T border[CN];
        for (int c = 0; c < CN; ++c) border[c] = saturate_cast<T>(tex_.borderValue()[c]);
        for (int x = xs.start; x < xs.end; ++x)
            for (int c = 0; c < CN; ++c) out[x * CN + c] = border[c];
    }

    //! Pixels xs of row y: the filter's row kernel where it offers one, the rest one by one.
    void shadeRow(int y, Range xs, Range kept, Quad_<R>* quads, uchar* status, Filtered& filtered, T* out) const {
        const Range run = filter_.shadeRun(footprints_, y, xs, out);
        shadePixels(y, Range(xs.start, run.start), kept, quads, status, filtered, out);
        shadePixels(y, Range(run.end, xs.end), kept, quads, status, filtered, out);
    }

    //! OpenCV's values of the pixels xs that hold them (`kept`), the
    //! hand-over's partner there, as plains with LANE_INTERPOLATED, so that
    //! the filter's lanes blend into them (FilterHooks::filterRun); done is 0
    //! for the others.
    void giveOpenCVs(Range xs, Range kept, Filtered& filtered, const T* out) const {
        std::fill(filtered.done.begin() + xs.start, filtered.done.begin() + xs.end, uchar(0));
        for (int x = std::max(xs.start, kept.start); x < std::min(xs.end, kept.end); ++x) {
            for (int c = 0; c < CN; ++c) filtered.plains[x * CN + c] = (WT)out[x * CN + c];
            filtered.done[x] = LANE_INTERPOLATED;
        }
    }

    //! `kept`: the pixels of the row that hold OpenCV's interpolation, left
    //! as they are where their footprints hold at most a texel.
    void shadePixels(int y, Range xs, Range kept, Quad_<R>* quads, uchar* status, Filtered& filtered, T* out) const {
        if (xs.size() <= 0) return;
        // The footprints of the row's projective run from the matrix, where
        // the filter takes them so; the others from the source.
        const ProjectiveRun run =
            filter_.takesMatrix() ? footprints_.projectiveRun(y, xs) : ProjectiveRun{Range(xs.end, xs.end), {}, false};
        const Range from = run.xs.empty() ? Range(xs.end, xs.end) : run.xs;
        giveOpenCVs(xs, kept, filtered, out);
        for (const Range part : {Range(xs.start, from.start), Range(from.end, xs.end)}) {
            if (part.empty()) continue;
            footprints_.row(y, part, quads, status);
            filter_.filterRun(quads + part.start, status + part.start, part.size(),
                              filtered.values.data() + part.start * CN, filtered.plains.data() + part.start * CN,
                              filtered.done.data() + part.start);
        }
        if (!from.empty())
            filter_.filterMatrixRun(run.toSource, y, from, quads, status, filtered.values.data(), filtered.plains.data(),
                                    filtered.done.data());
        for (int x = xs.start; x < xs.end; ++x) {
            const uchar done = filtered.done[x];
            if (done & LANE_FINAL) {
                for (int c = 0; c < CN; ++c) out[x * CN + c] = saturate_cast<T>(filtered.values[x * CN + c]);
                continue;
            }
            if (status[x] == FOOTPRINT_SKIP) continue;
            WT value[CN];
            const WT* value0 = done & LANE_FILTERED ? filtered.values.data() + x * CN : nullptr;
            const WT* plain0 = done & LANE_INTERPOLATED ? filtered.plains.data() + x * CN : nullptr;
            const bool interpolated = x >= kept.start && x < kept.end;
            // OpenCV interpolated the band's pixels too (the WarpPlan's region):
            // the hand-over's partner there.
            const T* openCVs = interpolated ? out + x * CN : nullptr;
            if (!shade(quads[x], status[x], interpolated, value0, plain0, openCVs, value)) continue;
            for (int c = 0; c < CN; ++c) out[x * CN + c] = saturate_cast<T>(value[c]);
        }
    }

    //! The pixel's value from its footprint; false where it is to stay as it
    //! is (`interpolated`: it holds OpenCV's interpolation, which a footprint
    //! of at most a texel keeps). `filtered` and `plain`: the filter's value
    //! and the interpolation where filterRun computed them, else null;
    //! `openCVs`: the pixel as OpenCV interpolated it, where that is the
    //! hand-over's partner, else null.
    bool shade(const Quad_<R>& q, uchar status, bool interpolated, const WT* filtered, const WT* plain,
               const T* openCVs, WT* value) const {
        if (status != FOOTPRINT_FILTER) {
            const WT* fill = status == FOOTPRINT_BORDER ? tex_.borderValue() : tex_.mean();
            for (int c = 0; c < CN; ++c) value[c] = fill[c];
            return true;
        }
        const auto take = [](const WT* from, WT* to) {
            for (int c = 0; c < CN; ++c) to[c] = from[c];
        };
        const auto filter = [&](WT* v) { return filtered ? take(filtered, v) : filter_.apply(q, v); };
        const auto interpolation = [&](WT* v) {
            if (plain) return take(plain, v);
            if (!openCVs) return interpolate(tex_, setup_.interpolation, q.centre.x, q.centre.y, v);
            for (int c = 0; c < CN; ++c) v[c] = (WT)openCVs[c];
        };
        if (!Filter<T, CN>::kHandover) return filter(value), true;
        // The hand-over (kHandoverEnd).
        const R area = quadArea(q);
        if (!(area > 1.0f)) {
            if (interpolated) return false;
            return interpolation(value), true;
        }
        filter(value);
        if (area < kHandoverEnd * kHandoverEnd) {
            WT blend[CN];
            interpolation(blend);
            const WT t = (WT)handoverShare(area);
            for (int c = 0; c < CN; ++c) value[c] = blend[c] + t * (value[c] - blend[c]);
        }
        return true;
    }

    const Texture<T, CN>& tex_;
    Filter<T, CN> filter_;
    const FilterSetup& setup_;
    const FootprintSource& footprints_;
    Mat& dst_;
};


//! The last level that a call through Filter reads: where every footprint
//! is one quad moved (an affine map, FootprintSource::affineMap), the level
//! its filter reads it at, the quad grown by kLevelSlack, so that no pixel's
//! rounding (about 1e-7 of its size) takes it further; the pyramid's top
//! elsewhere.
template <class Filter, typename R>
int lastLevelRead(const FootprintSource& footprints, const FilterSetup& setup, int top) {
    constexpr double kLevelSlack = 1.001;
    const glm::dmat3* affine = footprints.affineMap();
    if (!affine) return top;
    return levelOf(Filter::levelRead(affineFootprint<R>(*affine, kLevelSlack), setup), top);
}

//! The rows of dst under Filter, on the levels the call reads.
template <typename T, int CN, template <typename, int> class Filter>
void runFiltered(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
                 const Scalar& borderValue, const FilterSetup& setup) {
    const int last = lastLevelRead<Filter<T, CN>, WorkType<T>>(footprints, setup, pyramid.levels() - 1);
    const Texture<T, CN> tex(pyramid, borderMode, borderValue, last,
                             levelMargin(footprints.affineMap(), pyramid.level(0).size(), dst.size(), borderMode, last));
    const double stripes = std::max(1.0, dst.total() / 16384.0);
    parallel_for_(Range(0, dst.rows), WarpRows<T, CN, Filter>(tex, setup, footprints, dst), stripes);
}

template <typename T, int CN>
void runTyped(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
              const Scalar& borderValue, const FilterSetup& setup) {
    switch (setup.params.filter) {
    case FILTER_TRILINEAR:
        return runFiltered<T, CN, TrilinearFilter>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case FILTER_EWA: return runFiltered<T, CN, EwaFilter>(pyramid, footprints, dst, borderMode, borderValue, setup);
    default: return runFiltered<T, CN, GaussianFilter>(pyramid, footprints, dst, borderMode, borderValue, setup);
    }
}

//! f(T(), std::integral_constant<int, CN>()) for the depth T and the channel
//! count CN (1 to 4) of `type`.
template <class F>
void withType(int type, F&& f) {
    const auto withChannels = [&](auto t) {
        switch (CV_MAT_CN(type)) {
        case 1: return f(t, std::integral_constant<int, 1>());
        case 2: return f(t, std::integral_constant<int, 2>());
        case 3: return f(t, std::integral_constant<int, 3>());
        default: return f(t, std::integral_constant<int, 4>());
        }
    };
    withDepth(CV_MAT_DEPTH(type), withChannels);
}

} // namespace

//! This build's RunWarp: one dispatch on depth, channels and filter per call.
void runWarp(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
             const Scalar& borderValue, const FilterSetup& setup) {
    withType(dst.type(), [&](auto t, auto cn) {
        runTyped<decltype(t), decltype(cn)::value>(pyramid, footprints, dst, borderMode, borderValue, setup);
    });
}

// The tests' probes (kernel_builds.hpp's KernelProbes).
namespace {

bool probeCoverageRow(const Quad& q, float v, int u0, int stride, int n, const WeightTable& profile, float* fast,
                      float* reference) {
    EdgeCoverage<float> edges;
    if (!edges.build(q)) return false;
    edges.weightRow(v, u0, stride, n, profile, fast);
    weightRowOneByOne(edges, v, u0, stride, n, profile, reference);
    return true;
}

//! f(texture, T(), std::integral_constant<int, CN>()) for the pyramid's
//! Texture<T, CN> under `borderMode`, where its work type is float.
template <class F>
void withFloatTexture(const Mipmap& pyramid, F&& f, int borderMode = BORDER_REPLICATE) {
    const int depth = CV_MAT_DEPTH(pyramid.type());
    CV_CheckDepth(depth, depth == CV_8U || depth == CV_16U || depth == CV_32F, "the probes take 8U, 16U or 32F");
    withType(pyramid.type(), [&](auto t, auto cn) {
        using T = decltype(t);
        if constexpr (std::is_same<WorkType<T>, float>::value)
            f(Texture<T, decltype(cn)::value>(pyramid, borderMode, Scalar()), t, cn);
    });
}

void probeBlocksAndRows(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count,
                        float* blocks, float* rows) {
    withFloatTexture(pyramid, [&](const auto& tex, auto t, auto cn) {
        using T = decltype(t);
        constexpr int CN = decltype(cn)::value;
        const auto run = [&](const auto& filter) {
            for (int i = 0; i < count; ++i) {
                filter.apply(footprints[i], blocks + i * CN);
                filter.applyByRows(footprints[i], rows + i * CN);
            }
        };
        if (setup.params.filter == FILTER_EWA) run(EwaFilter<T, CN>(tex, setup));
        else run(GaussianFilter<T, CN>(tex, setup));
    });
}

void probeLanes(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count, float* values,
                float* plains, uchar* done, float* interpolated) {
    CV_CheckDepthEQ(CV_MAT_DEPTH(pyramid.type()), CV_8U, "filterRun takes pixels together in 8-bit pyramids");
    withType(pyramid.type(), [&](auto t, auto cn) {
        using T = decltype(t);
        constexpr int CN = decltype(cn)::value;
        if constexpr (std::is_same<T, uchar>::value) {
            const Texture<T, CN> tex(pyramid, BORDER_REPLICATE, Scalar());
            const std::vector<uchar> status(count, FOOTPRINT_FILTER);
            std::fill(done, done + count, uchar(0)); // no partner given (FilterHooks::filterRun)
            if (setup.params.filter == FILTER_EWA)
                EwaFilter<T, CN>(tex, setup).filterRun(footprints, status.data(), count, values, plains, done);
            else GaussianFilter<T, CN>(tex, setup).filterRun(footprints, status.data(), count, values, plains, done);
            for (int i = 0; i < count; ++i)
                interpolate(tex, INTER_LINEAR, footprints[i].centre.x, footprints[i].centre.y, interpolated + i * CN);
        }
    });
}

void probeTrilinear(const Mipmap& pyramid, const FilterSetup& setup, int borderMode, const Quad* footprints,
                    int count, float* values, float* lambdas) {
    withFloatTexture(
        pyramid,
        [&](const auto& tex, auto t, auto cn) {
            constexpr int CN = decltype(cn)::value;
            const TrilinearFilter<decltype(t), CN> filter(tex, setup);
            for (int i = 0; i < count; ++i) {
                filter.apply(footprints[i], values + i * CN);
                lambdas[i] = lodJacobian(footprints[i]);
            }
        },
        borderMode);
}

int probeLevelsRead(const Mipmap& pyramid, const FootprintSource& footprints, const FilterSetup& setup) {
    const int top = pyramid.levels() - 1;
    int last = top;
    withDepth(CV_MAT_DEPTH(pyramid.type()), [&](auto t) {
        using T = decltype(t);
        using R = WorkType<T>;
        switch (setup.params.filter) {
        case FILTER_TRILINEAR: last = lastLevelRead<TrilinearFilter<T, 1>, R>(footprints, setup, top); break;
        case FILTER_EWA: last = lastLevelRead<EwaFilter<T, 1>, R>(footprints, setup, top); break;
        default: last = lastLevelRead<GaussianFilter<T, 1>, R>(footprints, setup, top); break;
        }
    });
    return last + 1;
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
