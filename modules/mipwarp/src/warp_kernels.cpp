// The per-pixel pipeline shared by every filter: status -> hand-over between
// interpolation and footprint filtering -> saturating store.
#include "warp_driver.hpp"

#include "arguments.hpp"
#include "channels.hpp"

#include "filter_ewa.hpp"
#include "filter_gaussian.hpp"
#include "filter_trilinear.hpp"

#include <vector>

namespace cv {
namespace mipwarp {
namespace {

//! Whether a filter shades a homography's interior runs with a row kernel of
//! its own (a `kRowKernel` that is true, and shadeRow).
template <class F, class = void>
struct HasRowKernel : std::false_type {};
template <class F>
struct HasRowKernel<F, decltype((void)F::kRowKernel)> : std::integral_constant<bool, F::kRowKernel> {};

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
            Range run(0, 0); // what the row kernel takes
            if constexpr (HasRowKernel<Filter<T, CN>>::value) {
                if (const Matx33d* H = footprints_.homography()) {
                    run = footprints_.interior(y, Range(0, dst_.cols));
                    if (!run.empty()) filter_.shadeRow(*H, y, run, out);
                }
            }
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
        // The hand-over from interpolation to footprint filtering, which the
        // paper leaves open: a footprint of one texel or less is reconstructed
        // by the interpolation flag (so a 1:1 warp is exact), one whose side
        // sqrt(area) is kHandoverEnd texels or more is filtered, and in between
        // the two blend linearly in the side, so that no seam shows where the
        // magnification ends. A short blend measured best (docs/quality.md):
        // the filter is the better estimate of the pixel as soon as it minifies.
        constexpr R kHandoverEnd = R(1.25);
        const R area = quadArea(q); // the side's square, so that only the blend needs its root
        if (!(area > 1.0f)) return tex_.interpolate(setup_.interpolation, q.centre.x, q.centre.y, value);
        filter_.apply(q, value);
        if (area < kHandoverEnd * kHandoverEnd) {
            const R side = std::sqrt(area);
            WT interpolated[CN];
            tex_.interpolate(setup_.interpolation, q.centre.x, q.centre.y, interpolated);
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

//! Channels c0 .. c0 + n - 1 of m, as an image of their own.
Mat channelsOf(const Mat& m, int c0, int n) {
    Mat part(m.size(), CV_MAKETYPE(m.depth(), n));
    copyChannels(m, c0, part, 0, n);
    return part;
}

// More than 4 channels: groups of 4 (the last one fewer), each warped as an
// image of its own, which is each channel warped alone since channels never
// mix; channel c takes borderValue[c % 4] as in cv2, so every group takes
// borderValue itself.
void runGroups(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
               const Scalar& borderValue, const FilterSetup& setup) {
    for (int c0 = 0; c0 < dst.channels(); c0 += 4) {
        const int n = std::min(4, dst.channels() - c0);
        std::vector<Mat> levels;
        for (int k = 0; k < pyramid.levels(); ++k) levels.push_back(channelsOf(pyramid.level(k), c0, n));
        Mat part = borderMode == BORDER_TRANSPARENT ? channelsOf(dst, c0, n) : Mat(dst.size(), levels[0].type());
        runWarp(Mipmap::fromLevels(levels), footprints, part, borderMode, borderValue, setup);
        copyChannels(part, 0, dst, c0, n);
    }
}

} // namespace

void renderWarp(const Mipmap& pyramid, const FootprintSource& footprints, OutputArray _dst, Size dsize,
                int interpolation, int borderMode, const Scalar& borderValue, const WarpParams& params) {
    const FilterSetup setup(params, interpolation);
    createDestination(_dst, dsize, pyramid.type());
    Mat dst = _dst.getMat();
    renderApartFrom(pyramid.level(0), dst, borderMode, [&](Mat& target) {
        if (target.channels() > 4) return runGroups(pyramid, footprints, target, borderMode, borderValue, setup);
        runWarp(pyramid, footprints, target, borderMode, borderValue, setup);
    });
}

} // namespace mipwarp
} // namespace cv
