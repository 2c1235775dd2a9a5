// FILTER_TRILINEAR, the classic MIPmap (Williams 1983) the paper compares
// against: bilinear reads on the two levels around the Jacobian rule's
// lambda, blended. sample() is the reference of its row kernel (trilinear_rows-inl.h).
#include "filter_setup.hpp"
#include "filters-inl.h"
#include "footprint_source.hpp"
#include "level_of_detail-inl.h"
#include "reconstruction-inl.h"
#include "trilinear_rows-inl.h"

#include <memory>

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

    //! The coarser of the two levels that `q` blends (blendLevels), not
    //! clamped to the pyramid; where it is magnified, level 1, which the row
    //! kernel reads with weight 0.
    static int levelRead(const Quad_<R>& q, const FilterSetup&) {
        const R lambda = lodJacobian(q);
        return lambda > 0 ? (int)std::min(lambda, R(1 << 20)) + 1 : 1;
    }

    //! The filter at level-0 point (x, y) for level of detail `lambda`.
    void sample(R x, R y, R lambda, WT* out) const {
        blendLevels<WT, CN>(
            lambda, tex_.top(), out,
            [&](int k, WT* level) { bilinear(tex_, k, toLevel(x, k), toLevel(y, k), level); },
            [&](WT* level) { interpolate(tex_, interpolation_, x, y, level); });
    }

    //! The row-kernel hook (WarpRows): 8-bit and float images shade the
    //! projective run of row y with TrilinearRows and return it (under the
    //! modes that extend the image, the filtered run); other types take apply().
    Range shadeRun(const FootprintSource& footprints, int y, Range xs, T* out) const {
        if constexpr (!kRowKernel) {
            return Range(xs.start, xs.start);
        } else {
            const ProjectiveRun run = footprints.projectiveRun(y, xs);
            const Range shaded = rows_.extends() && run.wholeRow ? filteredRun(footprints, run.toSource, y, xs) : run.xs;
            if (shaded.empty()) return shaded;
            rows_.shade(run.toSource, y, shaded, out, [this](float u, float v, float lambda, T* pixel) {
                WT value[CN];
                sample(u, v, lambda, value);
                for (int c = 0; c < CN; ++c) pixel[c] = saturate_cast<T>(value[c]);
            });
            return shaded;
        }
    }

private:
    //! Under the modes that extend the image a homography's footprint is
    //! FOOTPRINT_FILTER (moved by whole periods under BORDER_WRAP and
    //! BORDER_REFLECT*) wherever its corners lie in front of the camera and it
    //! is bounded (footprint_classifier.cpp); the row kernel moves it itself,
    //! and reads the levels' margins past the source as the filter does (a
    //! pixel whose taps lie farther goes to the reference). The pixels of xs
    //! whose corners have w >= kFlat (|a| + |b|), found in closed form (w =
    //! a X + b Y + c is affine in the destination), less those at the run's
    //! ends that the classifier does not filter (a
    //! footprint grows as w falls, so the unbounded ones lie at the ends).
    //! Nearer the horizon w changes by more than 1/32 across the pixel, its
    //! quad is no longer the parallelogram of the Jacobian at its centre, and
    //! the kernel's lambda (docs/derivations.md) would leave apply()'s.
    Range filteredRun(const FootprintSource& footprints, const glm::dmat3& H, int y, Range xs) const {
        constexpr double kFlat = 16;
        const Range none(xs.start, xs.start);
        // w's least over pixel x's corners (x +- 1/2, y +- 1/2) is a x + b y + c - (|a| + |b|) / 2.
        const double a = H[0].z, b = H[1].z;
        const double lowest = b * y + H[2].z - (0.5 + kFlat) * (std::abs(a) + std::abs(b));
        double first = xs.start, last = xs.end - 1;
        if (a > 0) first = std::max(first, std::floor(-lowest / a) + 1);
        else if (a < 0) last = std::min(last, std::ceil(-lowest / a) - 1);
        else if (!(lowest > 0)) return none;
        if (!(first <= last)) return none;
        Range run((int)first, (int)last + 1);
        // Room for footprints.row's indices, which are the row's own.
        std::unique_ptr<Quad_<R>[]> quads(new Quad_<R>[run.end]);
        std::unique_ptr<uchar[]> status(new uchar[run.end]);
        const auto filtered = [&](int x) {
            footprints.row(y, Range(x, x + 1), quads.get(), status.get());
            return status[x] == FOOTPRINT_FILTER;
        };
        while (!run.empty() && !filtered(run.start)) ++run.start;
        while (!run.empty() && !filtered(run.end - 1)) --run.end;
        return run;
    }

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
