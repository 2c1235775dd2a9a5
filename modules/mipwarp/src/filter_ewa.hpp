// FILTER_EWA, the smooth mode: Heckbert's elliptical weighted average (1989)
// of the pixel's Gaussian exp(-2 r^2) over its disc of radius 1 px, the
// renderers' pixel. The disc maps through the Jacobian to an ellipse, widened
// by the bilinear tent's variance, cut at its edge and read on one level, the
// finest where it holds at most kMaxTexels texels (docs/quality.md, "The
// smooth mode"); small ellipses inside the level in blocks of four texels.
#include "block_sums.hpp"
#include "filter_setup.hpp"
#include "footprint_source.hpp"
#include "pixel_ellipse.hpp"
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
    //! Magnified pixels are the flags' interpolation, as cv2's (WarpRows).
    static constexpr bool kHandover = true;
    //! The texel budget of the chosen level's ellipse.
    static constexpr float kMaxTexels = 128.0f;
    //! Added to the ellipse's matrix, in texels^2 of its level: the bilinear
    //! tent's variance per axis, 1/6, over the cut Gaussian's, 0.1717 per unit
    //! of the matrix, so that the kernel's variance is the reference's (the
    //! pixel's Gaussian convolved with the tent), and no ellipse is thinner
    //! than a texel.
    static constexpr float kWidening = 0.97f;
    //! Longest side scanned texel by texel: the budget's ellipse is at most
    //! 2 kMaxTexels / (pi sqrt(kWidening)) long; only the top level, where
    //! the budget may not hold, takes a stride.
    static constexpr float kMaxSide = 96.0f;

    EwaFilter(const Texture<T, CN>& tex, const FilterSetup&) : tex_(tex) {}

    void apply(const Quad_<R>& q, WT* out) const { filter(q, true, out); }
    //! apply() through the per-texel row scan alone: the reference that the
    //! block kernel is tested against.
    void applyByRows(const Quad_<R>& q, WT* out) const { filter(q, false, out); }
    //! The row-kernel hook (WarpRows): none, every pixel takes apply().
    Range shadeRun(const FootprintSource&, int, Range xs, T*) const { return Range(xs.start, xs.start); }

private:
    void filter(const Quad_<R>& q, bool blocks, WT* out) const {
        const PixelEllipse<R> pixel(q);
        const int k = levelOf(pixel.level((R)kWidening, (R)kMaxTexels), tex_.top());
        const LevelEllipse<R> e(pixel, q.centre, k, (R)kWidening);
        if (!(e.det > 0)) return bilinear(tex_, k, e.cx, e.cy, out);
        const int stride = std::max(1, (int)std::ceil(std::max(e.i1 - e.i0, e.j1 - e.j0) / kMaxSide));
        if constexpr (std::is_same<R, float>::value) {
            // The common ellipse, inside the level: relative to its box's first texel.
            if (blocks && stride == 1 && tex_.readable(k, e.i0, e.i1 + 4, e.j0, e.j1)) {
                Accumulator<T, CN> acc;
                acc.relativeTo(tex_.level(k).template ptr<T>(e.j0) + e.i0 * CN, tex_.borderValue());
                scanBlocks(e, k, acc);
                return finish(acc, e, k, out);
            }
        }
        Accumulator<T, CN> acc = tex_.accumulatorAt(k, cvRound(e.cx), cvRound(e.cy));
        scanRows(e, k, stride, acc);
        finish(acc, e, k, out);
    }

    void finish(const Accumulator<T, CN>& acc, const LevelEllipse<R>& e, int k, WT* out) const {
        // Every weight is positive (exp(-2 Q) > 0.13): only an empty ellipse sums to 0.
        if (!(acc.total() > 0)) return bilinear(tex_, k, e.cx, e.cy, out);
        acc.result(tex_.borderValue(), out);
    }

    //! Each row's span texel by texel, through the border; Q clamped to the
    //! edge against rounding.
    void scanRows(const LevelEllipse<R>& e, int k, int stride, Accumulator<T, CN>& acc) const {
        for (int j = e.j0; j <= e.j1; j += stride) {
            const EllipseRow<R> r = e.row(j);
            tex_.scanRow(k, j, r.i0, r.i1, stride, [&](int i, const T* texel) {
                const R du = (R)i - r.mid;
                acc.add(texel, expMinus2(std::min(e.qa * du * du + r.qMin, R(1))));
            });
        }
    }

    //! scanRows at stride 1, four texels at a time straight from the rows,
    //! the same weights lane by lane: the caller checked that the bounding
    //! box, its last column followed by the four that a group and the
    //! 3-channel BlockSum reach past it, lies inside the level. Lanes past
    //! the span weigh 0. Float geometry only.
    void scanBlocks(const LevelEllipse<float>& e, int k, Accumulator<T, CN>& acc) const {
        const Mat& level = tex_.level(k);
        const v_float32x4 qa = v_setall_f32(e.qa), one = v_setall_f32(1.0f);
        BlockSum<T, CN> sum(acc);
        for (int j = e.j0; j <= e.j1; ++j) {
            const EllipseRow<float> r = e.row(j);
            if (r.i0 > r.i1) continue;
            const T* texels = level.ptr<T>(j) + r.i0 * CN;
            const v_float32x4 mid = v_setall_f32(r.mid), qMin = v_setall_f32(r.qMin);
            const v_int32x4 last = v_setall_s32(r.i1);
            v_int32x4 i = v_setall_s32(r.i0) + v_int32x4(0, 1, 2, 3);
            for (int g = r.i0; g <= r.i1; g += 4, texels += 4 * CN, i = i + v_setall_s32(4)) {
                const v_float32x4 du = v_cvt_f32(i) - mid;
                const v_float32x4 q = v_min(qa * du * du + qMin, one);
                sum.add(texels, expMinus2(q) & v_reinterpret_as_f32(i <= last));
            }
        }
        sum.addTo(acc);
    }

    const Texture<T, CN>& tex_;
};

MIPWARP_SIMD_END

#endif
