// The row driver shared by every filter: a filter's row kernel where it
// offers one (shadeRun), then per pixel its status, the hand-over between
// interpolation and footprint filtering, and the saturating store.
#include "filter_setup.hpp"
#include "footprint_source.hpp"
#include "quad_measures.hpp"
#include "reconstruction.hpp"

#include <vector>

#if defined(MIPWARP_WARP_ROWS_HPP) == defined(MIPWARP_SIMD_TOGGLE)
#ifdef MIPWARP_WARP_ROWS_HPP
#undef MIPWARP_WARP_ROWS_HPP
#else
#define MIPWARP_WARP_ROWS_HPP
#endif

namespace cv {
namespace mipwarp {
namespace MIPWARP_SIMD {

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

} // namespace MIPWARP_SIMD
} // namespace mipwarp
} // namespace cv

#endif
