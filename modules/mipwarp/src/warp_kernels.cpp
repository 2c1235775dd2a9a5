// The kernels' builds, this file compiled once per instruction set by
// Highway's foreach_target.h (simd_build.hpp): the row driver shared by every
// filter (a filter's row kernel where it offers one, then per pixel its
// status, the hand-over between interpolation and footprint filtering, and
// the saturating store), instantiated for every type, channel count and
// filter; and, once, chooseKernels, which picks the build.

// The builds: EMU128 (the compiler's baseline, any x86-64), SSE4, AVX2 and
// AVX3 (AVX-512 F/BW/DQ/VL); SSSE3 would be SSE4's twin.
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "warp_kernels.cpp"
#include <hwy/foreach_target.h>

#include "kernel_builds.hpp"

#include "filter_ewa-inl.h"
#include "filter_gaussian-inl.h"
#include "filter_trilinear-inl.h"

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
            if (kept.empty()) {
                shadeRow(y, near.xs, kept, quads.data(), status.data(), out);
                continue;
            }
            const Range magnified = footprints_.atMostOneTexel(y, kept);
            shadeRow(y, Range(near.xs.start, magnified.start), kept, quads.data(), status.data(), out);
            shadeRow(y, Range(magnified.end, near.xs.end), kept, quads.data(), status.data(), out);
        }
    }

private:
    //! Pixels xs of a row that all have status `outside`: the border value, or left as they are.
    void fill(Range xs, uchar outside, T* out) const {
        if (outside != FOOTPRINT_BORDER) return;
        T border[CN];
        for (int c = 0; c < CN; ++c) border[c] = saturate_cast<T>(tex_.borderValue()[c]);
        for (int x = xs.start; x < xs.end; ++x)
            for (int c = 0; c < CN; ++c) out[x * CN + c] = border[c];
    }

    //! Pixels xs of row y: the filter's row kernel where it offers one, the rest one by one.
    void shadeRow(int y, Range xs, Range kept, Quad_<R>* quads, uchar* status, T* out) const {
        const Range run = filter_.shadeRun(footprints_, y, xs, out);
        shadePixels(y, Range(xs.start, run.start), kept, quads, status, out);
        shadePixels(y, Range(run.end, xs.end), kept, quads, status, out);
    }

    //! `kept`: the pixels of the row that hold OpenCV's interpolation, left
    //! as they are where their footprints hold at most a texel.
    void shadePixels(int y, Range xs, Range kept, Quad_<R>* quads, uchar* status, T* out) const {
        if (xs.empty()) return;
        footprints_.row(y, xs, quads, status);
        for (int x = xs.start; x < xs.end; ++x) {
            if (status[x] == FOOTPRINT_SKIP) continue;
            WT value[CN];
            if (!shade(quads[x], status[x], x >= kept.start && x < kept.end, value)) continue;
            for (int c = 0; c < CN; ++c) out[x * CN + c] = saturate_cast<T>(value[c]);
        }
    }

    //! The pixel's value from its footprint; false where it is to stay as it
    //! is (`interpolated`: it holds OpenCV's interpolation, which a footprint
    //! of at most a texel keeps).
    bool shade(const Quad_<R>& q, uchar status, bool interpolated, WT* value) const {
        if (status != FOOTPRINT_FILTER) {
            const WT* fill = status == FOOTPRINT_BORDER ? tex_.borderValue() : tex_.mean();
            for (int c = 0; c < CN; ++c) value[c] = fill[c];
            return true;
        }
        if (!Filter<T, CN>::kHandover) return filter_.apply(q, value), true;
        // The hand-over (docs/quality.md): interpolation up to a footprint of
        // one texel, the filter from a side of kHandoverEnd texels, linear in
        // the side between.
        constexpr R kHandoverEnd = R(1.25);
        const R area = quadArea(q);
        if (!(area > 1.0f)) {
            if (interpolated) return false;
            return interpolate(tex_, setup_.interpolation, q.centre.x, q.centre.y, value), true;
        }
        filter_.apply(q, value);
        if (area < kHandoverEnd * kHandoverEnd) {
            const R side = std::sqrt(area);
            WT plain[CN];
            interpolate(tex_, setup_.interpolation, q.centre.x, q.centre.y, plain);
            const WT t = (WT)((side - 1.0f) / (kHandoverEnd - 1.0f));
            for (int c = 0; c < CN; ++c) value[c] = plain[c] + t * (value[c] - plain[c]);
        }
        return true;
    }

    const Texture<T, CN>& tex_;
    Filter<T, CN> filter_;
    const FilterSetup& setup_;
    const FootprintSource& footprints_;
    Mat& dst_;
};


template <typename T, int CN>
void runTyped(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
              const Scalar& borderValue, const FilterSetup& setup) {
    const Texture<T, CN> tex(pyramid, borderMode, borderValue);
    const Range rows(0, dst.rows);
    const double stripes = std::max(1.0, dst.total() / 16384.0);
    switch (setup.params.filter) {
    case FILTER_TRILINEAR:
        parallel_for_(rows, WarpRows<T, CN, TrilinearFilter>(tex, setup, footprints, dst), stripes);
        break;
    case FILTER_EWA:
        parallel_for_(rows, WarpRows<T, CN, EwaFilter>(tex, setup, footprints, dst), stripes);
        break;
    default:
        parallel_for_(rows, WarpRows<T, CN, GaussianFilter>(tex, setup, footprints, dst), stripes);
        break;
    }
}

template <typename T>
void runDepth(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
              const Scalar& borderValue, const FilterSetup& setup) {
    switch (dst.channels()) {
    case 1: return runTyped<T, 1>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case 2: return runTyped<T, 2>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case 3: return runTyped<T, 3>(pyramid, footprints, dst, borderMode, borderValue, setup);
    default: return runTyped<T, 4>(pyramid, footprints, dst, borderMode, borderValue, setup);
    }
}

} // namespace

//! This build's RunWarp: one dispatch on depth, channels and filter per call.
void runWarp(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
             const Scalar& borderValue, const FilterSetup& setup) {
    switch (dst.depth()) {
    case CV_8U: return runDepth<uchar>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case CV_16U: return runDepth<ushort>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case CV_16S: return runDepth<short>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case CV_32F: return runDepth<float>(pyramid, footprints, dst, borderMode, borderValue, setup);
    default: return runDepth<double>(pyramid, footprints, dst, borderMode, borderValue, setup);
    }
}

MIPWARP_SIMD_END

#if HWY_ONCE
// Compiled once, after every build.
#include <cstdlib>

namespace cv {
namespace mipwarp {
namespace {

//! Whether this CPU runs Highway target `target`, as OpenCV sees it, so that
//! OPENCV_CPU_DISABLE turns builds off. Each build may use what its target
//! compiles for (hwy/ops/set_macros-inl.h): SSE4 also SSSE3 and SSE4.2, AVX2
//! also FMA and F16C (and BMI1/2, which every AVX2 CPU has), AVX3 AVX-512
//! F/BW/DQ/VL, which OpenCV's Skylake-X group holds.
bool runsTarget(int64_t target) {
    const auto has = [](std::initializer_list<int> features) {
        for (const int f : features)
            if (!checkHardwareSupport(f)) return false;
        return true;
    };
    const bool sse4 = has({CV_CPU_SSSE3, CV_CPU_SSE4_1, CV_CPU_SSE4_2});
    const bool avx2 = sse4 && has({CV_CPU_AVX, CV_CPU_AVX2, CV_CPU_FMA3, CV_CPU_FP16});
    switch (target) {
    case HWY_AVX3: return avx2 && has({CV_CPU_AVX512_SKX});
    case HWY_AVX2: return avx2;
    case HWY_SSE4: return sse4;
    default: return target == HWY_STATIC_TARGET;
    }
}

//! The builds compiled in, best first.
std::vector<KernelBuild> compiledBuilds() {
    std::vector<KernelBuild> builds;
    const auto add = [&](int64_t target, RunWarp runWarp) {
        builds.push_back(KernelBuild{hwy::TargetName(target), runWarp, runsTarget(target)});
    };
#if HWY_TARGETS & HWY_AVX3
    add(HWY_AVX3, &N_AVX3::runWarp);
#endif
#if HWY_TARGETS & HWY_AVX2
    add(HWY_AVX2, &N_AVX2::runWarp);
#endif
#if HWY_TARGETS & HWY_SSE4
    add(HWY_SSE4, &N_SSE4::runWarp);
#endif
    add(HWY_STATIC_TARGET, &HWY_STATIC_DISPATCH(runWarp));
    return builds;
}

} // namespace

const std::vector<KernelBuild>& kernelBuilds() {
    static const std::vector<KernelBuild> builds = compiledBuilds();
    return builds;
}

KernelBuild chooseKernels() {
    const std::vector<KernelBuild>& builds = kernelBuilds();
    // MIPWARP_KERNELS=<name> (tests, benchmarks): that build or, where the
    // CPU does not run it, the best below it.
    const char* cap = std::getenv("MIPWARP_KERNELS");
    bool allowed = !cap || !*cap;
    for (const KernelBuild& b : builds) {
        allowed = allowed || toUpperCase(cap) == b.name;
        if (allowed && b.supported) return b;
    }
    return builds.back();
}

} // namespace mipwarp
} // namespace cv
#endif
