// The kernels' build, compiled once per instruction set (simd_build.hpp): the
// row driver shared by every filter (a filter's row kernel where it offers
// one, then per pixel its status, the hand-over between interpolation and
// footprint filtering, and the saturating store), instantiated for every type,
// channel count and filter; and chooseKernels, which picks the build.
#include "kernel_builds.hpp"

#include "filter_ewa.hpp"
#include "filter_gaussian.hpp"
#include "filter_trilinear.hpp"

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
        for (int y = rows.start; y < rows.end; ++y) {
            T* out = dst_.ptr<T>(y);
            const Range run = filter_.shadeRun(footprints_, y, Range(0, dst_.cols), out);
            shadePixels(y, Range(0, run.start), quads.data(), status.data(), out);
            shadePixels(y, Range(run.end, dst_.cols), quads.data(), status.data(), out);
        }
    }

private:
    void shadePixels(int y, Range xs, Quad_<R>* quads, uchar* status, T* out) const {
        if (xs.empty()) return;
        footprints_.row(y, xs, quads, status);
        for (int x = xs.start; x < xs.end; ++x) {
            if (status[x] == FOOTPRINT_SKIP) continue;
            WT value[CN];
            shade(quads[x], status[x], value);
            for (int c = 0; c < CN; ++c) out[x * CN + c] = saturate_cast<T>(value[c]);
        }
    }

    void shade(const Quad_<R>& q, uchar status, WT* value) const {
        if (status != FOOTPRINT_FILTER) {
            const WT* fill = status == FOOTPRINT_BORDER ? tex_.borderValue() : tex_.mean();
            for (int c = 0; c < CN; ++c) value[c] = fill[c];
            return;
        }
        if (!Filter<T, CN>::kHandover) return filter_.apply(q, value);
        // The hand-over (docs/quality.md): interpolation up to a footprint of
        // one texel, the filter from a side of kHandoverEnd texels, linear in
        // the side between.
        constexpr R kHandoverEnd = R(1.25);
        const R area = quadArea(q);
        if (!(area > 1.0f)) return interpolate(tex_, setup_.interpolation, q.centre.x, q.centre.y, value);
        filter_.apply(q, value);
        if (area < kHandoverEnd * kHandoverEnd) {
            const R side = std::sqrt(area);
            WT interpolated[CN];
            interpolate(tex_, setup_.interpolation, q.centre.x, q.centre.y, interpolated);
            const WT t = (WT)((side - 1.0f) / (kHandoverEnd - 1.0f));
            for (int c = 0; c < CN; ++c) value[c] = interpolated[c] + t * (value[c] - interpolated[c]);
        }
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

// Compiled once, after every build (HWY_ONCE with Highway): the one function
// that picks a build, here the only one.
namespace cv {
namespace mipwarp {

KernelBuild chooseKernels() { return KernelBuild{MIPWARP_SIMD_NAME, &MIPWARP_SIMD::runWarp}; }

} // namespace mipwarp
} // namespace cv
