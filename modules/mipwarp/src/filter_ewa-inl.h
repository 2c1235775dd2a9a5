// FILTER_EWA, the smooth mode: Heckbert's elliptical weighted average (1989)
// of the pixel's Gaussian exp(-2 r^2) over its disc of radius 1 px, the
// renderers' pixel. The disc maps through the Jacobian to an ellipse, widened
// by the bilinear tent's variance, cut at its edge and read on one level, the
// finest where it holds at most 4 M texels (docs/quality.md, "The smooth
// mode"); ellipses inside the level in groups of texels as wide as the
// build's vectors (block_sums-inl.h), and 8-bit pixels a row's lanes at a
// time (pixel_lanes-inl.h).
#include "block_sums-inl.h"
#include "filter_setup.hpp"
#include "filters-inl.h"
#include "footprint_source.hpp"
#include "pixel_ellipse-inl.h"
#include "pixel_lanes-inl.h"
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

//! FILTER_EWA for the footprints of `q` to be filtered that hold more than a
//! texel (the hand-over interpolates the rest), lanes = pixels, on the level
//! that the first of them reads, where their ellipses' boxes lie inside it:
//! PixelEllipse, its level and LevelEllipse lane by lane, each row's span
//! and each texel's exp(-2 Q) as EwaFilter's row scan computes them; the
//! others are left to the per-pixel kernel.
template <int CN>
void ewaLanes(const Texture<uchar, CN>& tex, float maxTexels, float widening, const LaneQuads& q,
              const LanePlains<CN>& plains, int n, float* values, uchar* done) {
    const LaneD d;
    const LaneDI di;
    const LaneV zero = hn::Zero(d), one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f), w = hn::Set(d, widening);
    auto take = hn::And(q.filter, hn::Gt(q.area, one));
    if (hn::AllFalse(d, take)) return;
    // PixelEllipse: quadJacobian's columns, then J J^T.
    const LaneV jx0 = hn::Mul(half, hn::Sub(hn::Add(hn::Sub(q.px[1], q.px[0]), q.px[2]), q.px[3]));
    const LaneV jy0 = hn::Mul(half, hn::Sub(hn::Add(hn::Sub(q.py[1], q.py[0]), q.py[2]), q.py[3]));
    const LaneV jx1 = hn::Mul(half, hn::Sub(hn::Add(hn::Sub(q.px[3], q.px[0]), q.px[2]), q.px[1]));
    const LaneV jy1 = hn::Mul(half, hn::Sub(hn::Add(hn::Sub(q.py[3], q.py[0]), q.py[2]), q.py[1]));
    const LaneV xx = hn::Add(hn::Mul(jx0, jx0), hn::Mul(jx1, jx1));
    const LaneV xy = hn::Add(hn::Mul(jx0, jy0), hn::Mul(jx1, jy1));
    const LaneV yy = hn::Add(hn::Mul(jy0, jy0), hn::Mul(jy1, jy1));
    // PixelEllipse::level.
    const LaneV D = hn::Max(hn::Sub(hn::Mul(xx, yy), hn::Mul(xy, xy)), zero), T = hn::Add(xx, yy);
    const float L = (maxTexels * maxTexels) / (float)(CV_PI * CV_PI) - widening * widening;
    const LaneV root = hn::Sqrt(hn::Add(hn::Mul(hn::Mul(hn::Set(d, widening * widening), T), T),
                                        hn::Mul(hn::Mul(hn::Set(d, 4.0f), D), hn::Set(d, L))));
    const LaneV x = hn::Div(hn::Set(d, 2 * L), hn::Add(hn::Mul(w, T), root));
    const LaneVI lambda = hn::ShiftRight<1>(hn::Add(ceilLog2Lanes(hn::Div(one, x)), hn::Set(di, 1)));
    const int k = oneLevel(lambda, tex.top(), take);
    // LevelEllipse.
    const float s = levelScale(k);
    const LaneV s2 = hn::Set(d, s * s), sk = hn::Set(d, s);
    const LaneV cx = hn::Sub(hn::Mul(hn::Add(q.cx, half), sk), half), cy = hn::Sub(hn::Mul(hn::Add(q.cy, half), sk), half);
    const LaneV a = hn::Add(hn::Mul(xx, s2), w), b = hn::Mul(xy, s2), c = hn::Add(hn::Mul(yy, s2), w);
    const LaneV det = hn::Sub(hn::Mul(a, c), hn::Mul(b, b));
    take = hn::And(take, hn::Gt(det, zero));
    const LaneV qa = hn::Div(c, det), invC = hn::Div(one, c);
    const LaneV slope = hn::Mul(b, invC), widthScale = hn::Mul(hn::Sqrt(det), invC);
    const LaneV halfW = hn::Sqrt(a), halfH = hn::Sqrt(c);
    const LaneVI i0 = hn::ConvertTo(di, hn::Ceil(hn::Sub(cx, halfW))), i1 = hn::ConvertTo(di, hn::Floor(hn::Add(cx, halfW)));
    const LaneVI j0 = hn::ConvertTo(di, hn::Ceil(hn::Sub(cy, halfH))), j1 = hn::ConvertTo(di, hn::Floor(hn::Add(cy, halfH)));
    // Stride 1: the ellipse holds at most twice the budget (EwaFilter::filter).
    const LaneV ellipseArea = hn::Mul(hn::Set(d, (float)CV_PI), hn::Sqrt(det));
    take = hn::And(take, hn::Not(hn::Gt(ellipseArea, hn::Set(d, 2 * maxTexels))));
    const Mat& image = tex.level(k);
    take = hn::And(take, windowInside<CN>(image, tex.margin(), i0, i1, j0, j1));
    if (hn::AllFalse(d, take) || !fitsOffsets(image, tex.margin())) return;

    const LaneWindow window(take, i0, i1, j0, j1, CN);
    LaneV column[kLaneWindow];
    for (int du = 0; du < window.width; ++du) column[du] = window.column(du);
    LaneV sums[CN], weight = zero;
    for (int ch = 0; ch < CN; ++ch) sums[ch] = zero;
    window.sum<CN>(image, [&](LaneVI, LaneV vf) {
        // LevelEllipse::row: the span [from, to] of the row's texels inside the ellipse.
        const LaneV dv = hn::Sub(vf, cy), rest = hn::Sub(c, hn::Mul(dv, dv));
        const LaneV mid = hn::Add(cx, hn::Mul(slope, dv)), qMin = hn::Mul(hn::Mul(dv, dv), invC);
        const LaneV halfSpan = hn::Mul(hn::Sqrt(hn::Max(rest, zero)), widthScale);
        const LaneV from = hn::ConvertTo(d, hn::Max(i0, hn::ConvertTo(di, hn::Ceil(hn::Sub(mid, halfSpan)))));
        const LaneV to = hn::ConvertTo(d, hn::Min(i1, hn::ConvertTo(di, hn::Floor(hn::Add(mid, halfSpan)))));
        const LaneV rowIn = hn::VecFromMask(d, hn::Ge(rest, zero));
        return [&, mid, qMin, from, to, rowIn](int du) {
            const LaneV u = column[du], offset = hn::Sub(u, mid);
            const LaneV in = hn::And(rowIn, hn::VecFromMask(d, hn::And(hn::Ge(u, from), hn::Le(u, to))));
            return hn::And(in, expMinus2(hn::Add(hn::Mul(hn::Mul(qa, offset), offset), qMin)));
        };
    }, sums, weight);
    finishLanes<CN>(sums, weight, take, q.area, plains, n, values, done);
}

template <typename T, int CN>
class Filters<T, CN>::EwaFilter : public LaneHooks<T, CN, EwaFilter> {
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
        : tex_(tex), maxTexels_(maxTexelsOf(setup)), linear_(setup.bilinearPartner()) {}

    void apply(const Quad_<R>& q, WT* out) const { filter(q, true, out); }

    //! The level that `q` is read at, not clamped to the pyramid.
    static int levelRead(const Quad_<R>& q, const FilterSetup& setup) {
        return PixelEllipse<R>(q).level((R)kWidening, (R)maxTexelsOf(setup));
    }
    //! apply() through the per-texel row scan alone: the reference that the
    //! block kernel is tested against.
    void applyByRows(const Quad_<R>& q, WT* out) const { filter(q, false, out); }

private:
    static float maxTexelsOf(const FilterSetup& setup) { return 4.0f * (float)setup.params.texels; }

    friend class LaneHooks<T, CN, EwaFilter>;
    //! LaneHooks: every 8-bit pixel goes to the lanes (ewaLanes).
    static constexpr bool takesLanes() { return true; }
    //! ewaLanes of up to kLanes pixels, for LaneHooks.
    auto group() const {
        return [this](const LaneQuads& lanes, const LanePlains<CN>& plains, int n, WT* values, uchar* done) {
            ewaLanes(tex_, maxTexels_, kWidening, lanes, plains, n, values, done);
        };
    }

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
                acc.relativeTo(tex_.row(k, e.j0) + e.i0 * CN, tex_.borderValue());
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
        const BlockD d;
        const BlockV qa = hn::Set(d, e.qa), step = hn::Set(d, (float)kBlockLanes);
        const BlockV lanes = hn::ConvertTo(d, hn::Iota(hn::Rebind<int32_t, BlockD>(), 0));
        BlockSum<T, CN> sum(acc);
        for (int j = e.j0; j <= e.j1; ++j) {
            const EllipseRow<float> r = e.row(j);
            if (r.i0 > r.i1) continue;
            const T* texels = tex_.row(k, j) + r.i0 * CN;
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
    bool linear_;     //!< the hand-over's partner is the lanes' bilinear (FilterSetup::bilinearPartner)
};

MIPWARP_SIMD_END

#endif
