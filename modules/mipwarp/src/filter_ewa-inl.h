// FILTER_EWA, the smooth mode: Heckbert's elliptical weighted average (1989)
// of the pixel's Gaussian exp(-2 r^2) over its disc of radius 1 px, the
// renderers' pixel. The disc maps through the Jacobian to an ellipse, widened
// by the bilinear tent's variance, cut at its edge and read on one level, the
// finest where it holds at most 4 M texels (docs/quality.md, "The smooth
// mode"); ellipses inside the level in groups of texels as wide as the
// build's vectors (block_sums-inl.h).
#include "block_sums-inl.h"
#include "filter_setup.hpp"
#include "filters-inl.h"
#include "footprint_source.hpp"
#include "pixel_ellipse-inl.h"
#include "reconstruction-inl.h"

#if defined(MIPWARP_FILTER_EWA_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_FILTER_EWA_INL_H
#undef MIPWARP_FILTER_EWA_INL_H
#else
#define MIPWARP_FILTER_EWA_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! expMinus2 (pixel_ellipse-inl.h) in every lane, the same multiplies and adds.
inline BlockV expMinus2(BlockV q) {
    const BlockD d;
    BlockV p = hn::Set(d, kExpMinus2[5]);
    for (int i = 4; i >= 0; --i) p = hn::Add(hn::Mul(p, q), hn::Set(d, kExpMinus2[i]));
    return p;
}

template <typename T, int CN>
class Filters<T, CN>::EwaFilter : public FilterHooks<T, CN> {
public:
    //! Magnified pixels are the flags' interpolation, as cv2's (WarpRows).
    static constexpr bool kHandover = true;
    //! Added to the ellipse's matrix, in texels^2 of its level: the bilinear
    //! tent's variance per axis, 1/6, over the cut Gaussian's, 0.1717 per unit
    //! of the matrix, so that the kernel's variance is the reference's (the
    //! pixel's Gaussian convolved with the tent), and no ellipse is thinner
    //! than a texel.
    static constexpr float kWidening = 0.97f;

    //! The budget: the disc's area is pi pixels, so 4 M texels read it at
    //! about the density at which FILTER_GAUSSIAN reads the pixel's square.
    EwaFilter(const Texture<T, CN>& tex, const FilterSetup& setup)
        : tex_(tex), maxTexels_(4.0f * (float)setup.params.texels) {}

    void apply(const Quad_<R>& q, WT* out) const { filter(q, true, out); }
    //! apply() through the per-texel row scan alone: the reference that the
    //! block kernel is tested against.
    void applyByRows(const Quad_<R>& q, WT* out) const { filter(q, false, out); }

private:
    void filter(const Quad_<R>& q, bool blocks, WT* out) const {
        const PixelEllipse<R> pixel(q);
        const int k = levelOf(pixel.level((R)kWidening, (R)maxTexels_), tex_.top());
        const LevelEllipse<R> e(pixel, q.centre, k, (R)kWidening);
        if (!(e.det > 0)) return bilinear(tex_, k, e.cx, e.cy, out);
        // Only on the top level may the ellipse hold more than the budget; one
        // holding more than twice as many is read every stride-th row and
        // column, about the budget's texels (docs/reliability.md).
        const R area = R(CV_PI) * std::sqrt(e.det);
        const int stride = area > 2 * maxTexels_ ? (int)std::ceil(std::sqrt(area / maxTexels_)) : 1;
        if constexpr (std::is_same<R, float>::value) {
            // The common ellipse, inside the level: relative to its box's first texel.
            if (blocks && stride == 1 && tex_.readable(k, e.i0, e.i1 + kBlockLanes, e.j0, e.j1)) {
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

    //! Each row's span texel by texel, through the border. (Q may pass 1 by
    //! rounding at the span's ends; the weight stays about e^-2 there.)
    void scanRows(const LevelEllipse<R>& e, int k, int stride, Accumulator<T, CN>& acc) const {
        for (int j = e.j0; j <= e.j1; j += stride) {
            const EllipseRow<R> r = e.row(j);
            tex_.scanRow(k, j, r.i0, r.i1, stride, [&](int i, const T* texel) {
                const R du = (R)i - r.mid;
                acc.add(texel, expMinus2(e.qa * du * du + r.qMin));
            });
        }
    }

    //! scanRows at stride 1, kBlockLanes texels at a time straight from the
    //! rows: the caller checked that the bounding box, its last column
    //! followed by the kBlockLanes that a group reaches past it, lies inside
    //! the level. Lanes past the span weigh 0 (du past its last texel's by
    //! half a texel: clear of rounding). Float geometry only.
    void scanBlocks(const LevelEllipse<float>& e, int k, Accumulator<T, CN>& acc) const {
        const Mat& level = tex_.level(k);
        const BlockD d;
        const BlockV qa = hn::Set(d, e.qa), step = hn::Set(d, (float)kBlockLanes);
        const BlockV lanes = hn::ConvertTo(d, hn::Iota(hn::Rebind<int32_t, BlockD>(), 0));
        BlockSum<T, CN> sum(acc);
        for (int j = e.j0; j <= e.j1; ++j) {
            const EllipseRow<float> r = e.row(j);
            if (r.i0 > r.i1) continue;
            const T* texels = level.ptr<T>(j) + r.i0 * CN;
            const BlockV qMin = hn::Set(d, r.qMin), end = hn::Set(d, (float)r.i1 - r.mid + 0.5f);
            BlockV du = hn::Add(hn::Set(d, (float)r.i0 - r.mid), lanes);
            for (int i = r.i0; i <= r.i1; i += kBlockLanes, texels += kBlockLanes * CN, du = hn::Add(du, step)) {
                const BlockV q = hn::Add(hn::Mul(hn::Mul(qa, du), du), qMin);
                sum.add(texels, hn::IfThenElseZero(hn::Lt(du, end), expMinus2(q)));
            }
        }
        sum.addTo(acc);
    }

    const Texture<T, CN>& tex_;
    float maxTexels_; //!< texels the chosen level's ellipse may hold
};

MIPWARP_SIMD_END

#endif
