// FILTER_EWA, the in-library quality reference: Heckbert's elliptical
// weighted average (1989) with the unit-texel clamp, exp(-2 r^2) inside the
// ellipse, the anisotropy capped, and the two levels around the minor axis
// blended as pbrt does.
#include "filter_setup.hpp"
#include "footprint_source.hpp"
#include "level_of_detail.hpp"
#include "reconstruction.hpp"

#if defined(MIPWARP_FILTER_EWA_HPP) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_FILTER_EWA_HPP
#undef MIPWARP_FILTER_EWA_HPP
#else
#define MIPWARP_FILTER_EWA_HPP
#endif

MIPWARP_SIMD_BEGIN

template <typename T, int CN>
class EwaFilter {
public:
    using WT = WorkType<T>;
    using R = WT; //!< the geometry's precision
    static constexpr bool kHandover = true;
    static constexpr float kMaxAnisotropy = 16.0f;
    static constexpr float kMaxSide = 4.0f * kMaxAnisotropy; //!< longest side scanned texel by texel

    EwaFilter(const Texture<T, CN>& tex, const FilterSetup& setup) : tex_(tex), weights_(setup.ewaWeights) {}

    void apply(const Quad_<R>& q, WT* out) const {
        // Principal axes of J J^T, the ellipse that the unit circle maps to.
        const auto J = quadJacobian(q);
        const R sxx = J[0].x * J[0].x + J[1].x * J[1].x;
        const R sxy = J[0].x * J[0].y + J[1].x * J[1].y;
        const R syy = J[0].y * J[0].y + J[1].y * J[1].y;
        const R mid = R(0.5) * (sxx + syy), dev = std::hypot(R(0.5) * (sxx - syy), sxy);
        const R major = std::sqrt(mid + dev);
        const R minor = std::max(std::sqrt(std::max(mid - dev, R(0))), major / kMaxAnisotropy);
        const R angle = R(0.5) * std::atan2(R(2) * sxy, sxx - syy);
        const Ellipse0 e{q.centre, std::cos(angle), std::sin(angle), major, minor};
        blendLevels<WT, CN>(
            lodOfLength(minor), tex_.top(), out, [&](int k, WT* level) { atLevel(e, k, level); },
            [&](WT* level) { atLevel(e, 0, level); });
    }
    //! The row-kernel hook (WarpRows): none, every pixel takes apply().
    Range shadeRun(const FootprintSource&, int, Range xs, T*) const { return Range(xs.start, xs.start); }

private:
    struct Ellipse0 {
        Vec2<R> centre;
        R cosA, sinA, major, minor; //!< axes in level-0 texels
    };

    void atLevel(const Ellipse0& e, int k, WT* out) const {
        const R s = levelScale(k);
        const R r1sq = e.major * e.major * s * s + 1, r2sq = e.minor * e.minor * s * s + 1;
        const R cc = e.cosA * e.cosA, ss = e.sinA * e.sinA, cs = e.cosA * e.sinA;
        // Conic Q(du, dv) = A du^2 + B du dv + C dv^2, equal to 1 on the ellipse.
        const R A = cc / r1sq + ss / r2sq, B = 2 * cs * (1 / r1sq - 1 / r2sq);
        const R C = ss / r1sq + cc / r2sq;
        const R halfW = std::sqrt(r1sq * cc + r2sq * ss), halfH = std::sqrt(r1sq * ss + r2sq * cc);
        const Vec2<R> c(toLevel(e.centre.x, k), toLevel(e.centre.y, k));
        const int stride = std::max(1, (int)std::ceil(2 * std::max(halfW, halfH) / kMaxSide));

        Accumulator<T, CN> acc = tex_.accumulatorAt(k, cvRound(c.x), cvRound(c.y));
        const int j1 = (int)std::floor(c.y + halfH);
        for (int j = (int)std::ceil(c.y - halfH); j <= j1; j += stride) {
            const R dv = (R)j - c.y;
            // Row span: the roots of A du^2 + (B dv) du + (C dv^2 - 1) = 0.
            const R disc = B * B * dv * dv - 4 * A * (C * dv * dv - 1);
            if (!(disc > 0)) continue;
            const R root = std::sqrt(disc), mid = -B * dv;
            const int i0 = (int)std::ceil(c.x + (mid - root) / (2 * A));
            const int i1 = (int)std::floor(c.x + (mid + root) / (2 * A));
            tex_.scanRow(k, j, i0, i1, stride, [&](int i, const T* texel) {
                const R du = (R)i - c.x;
                const R r2 = A * du * du + B * du * dv + C * dv * dv;
                acc.add(texel, (WT)weights_((float)std::min(r2, R(1))));
            });
        }
        if (!(acc.total() > 0)) return bilinear(tex_, k, c.x, c.y, out);
        acc.result(tex_.borderValue(), out);
    }

    const Texture<T, CN>& tex_;
    const WeightTable& weights_;
};

MIPWARP_SIMD_END

#endif
