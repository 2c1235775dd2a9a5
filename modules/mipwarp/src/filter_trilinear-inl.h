// FILTER_TRILINEAR, the classic MIPmap (Williams 1983) the paper compares
// against: bilinear reads on the two levels around the Jacobian rule's
// lambda, blended. sample() is the reference of its row kernel (trilinear_rows-inl.h).
#include "filter_setup.hpp"
#include "filters-inl.h"
#include "footprint_source.hpp"
#include "level_of_detail-inl.h"
#include "reconstruction-inl.h"
#include "trilinear_rows-inl.h"

#if defined(MIPWARP_FILTER_TRILINEAR_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_FILTER_TRILINEAR_INL_H
#undef MIPWARP_FILTER_TRILINEAR_INL_H
#else
#define MIPWARP_FILTER_TRILINEAR_INL_H
#endif

MIPWARP_SIMD_BEGIN

template <typename T, int CN>
class Filters<T, CN>::TrilinearFilter : public FilterHooks<T, CN> {
public:
    //! lambda <= 0 is magnification, which the filter itself hands to interpolation.
    static constexpr bool kHandover = false;

    TrilinearFilter(const Texture<T, CN>& tex, const FilterSetup& setup)
        : tex_(tex), interpolation_(setup.interpolation), rows_(tex, setup.interpolation) {}

    void apply(const Quad_<R>& q, WT* out) const { sample(q.centre.x, q.centre.y, lodJacobian(q), out); }

    //! The filter at level-0 point (x, y) for level of detail `lambda`.
    void sample(R x, R y, R lambda, WT* out) const {
        blendLevels<WT, CN>(
            lambda, tex_.top(), out,
            [&](int k, WT* level) { bilinear(tex_, k, toLevel(x, k), toLevel(y, k), level); },
            [&](WT* level) { interpolate(tex_, interpolation_, x, y, level); });
    }

    //! The row-kernel hook (WarpRows): 8-bit and float images shade the
    //! projective run of row y with TrilinearRows and return it; other types
    //! take apply().
    Range shadeRun(const FootprintSource& footprints, int y, Range xs, T* out) const {
        if constexpr (!kRowKernel) {
            return Range(xs.start, xs.start);
        } else {
            const ProjectiveRun run = footprints.projectiveRun(y, xs);
            if (run.xs.empty()) return run.xs;
            rows_.shade(run.toSource, y, run.xs, out, [this](float u, float v, float lambda, T* pixel) {
                WT value[CN];
                sample(u, v, lambda, value);
                for (int c = 0; c < CN; ++c) pixel[c] = saturate_cast<T>(value[c]);
            });
            return run.xs;
        }
    }

private:
    static constexpr bool kRowKernel = std::is_same<T, uchar>::value || std::is_same<T, float>::value;
    //! The row kernel, for the types it reads; an empty stand-in for the others.
    struct NoRows {
        NoRows(const Texture<T, CN>&, int) {}
    };

    const Texture<T, CN>& tex_;
    int interpolation_;
    typename std::conditional<kRowKernel, TrilinearRows<T, CN>, NoRows>::type rows_;
};

MIPWARP_SIMD_END

#endif
