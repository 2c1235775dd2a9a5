// The edge functions of Eqs. 4-5 that weigh FILTER_GAUSSIAN's texels: the
// paper's inside test and distance (EdgeRatios, LOD_PAPER) and the quad's
// cover of each texel's bilinear tent (EdgeCoverage, LOD_AREA; docs/quality.md).
#include "block_sums-inl.h"
#include "quad_measures-inl.h"
#include "weights.hpp"

#if defined(MIPWARP_EDGE_FUNCTIONS_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_EDGE_FUNCTIONS_INL_H
#undef MIPWARP_EDGE_FUNCTIONS_INL_H
#else
#define MIPWARP_EDGE_FUNCTIONS_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! Narrows [lo, hi] to the u where row v lies within Edges::reach of all
//! four edges a_i u + b_i v + c_i.
template <class Edges, typename R>
inline void edgeSpan(const Edges& e, R v, R& lo, R& hi) {
    for (int i = 0; i < 4; ++i) {
        R t = e.b[i] * v + e.c[i];
        if constexpr (Edges::reach != 0) t += Edges::reach;
        if (e.a[i] > 0) lo = std::max(lo, -t / e.a[i]);
        else if (e.a[i] < 0) hi = std::min(hi, -t / e.a[i]);
        else if (t < 0) hi = lo - 1;
    }
}

//! Edges::weight() at the n texels u0, u0 + stride, ... of row v, into w:
//! the row kernel of the reference loop.
template <class Edges, typename R>
void weightRowOneByOne(const Edges& edges, R v, int u0, int stride, int n, const WeightTable& profile, R* w) {
    for (int t = 0; t < n; ++t) w[t] = edges.weight((R)(u0 + t * stride), v, profile);
}

//! The four edge functions of Eqs. 4-5, each divided by its value at the
//! projected centre: r_i(u, v) = E_i(u, v) / E_i,max is an affine function,
//! 1 at the centre and 0 on edge i, and the normalisation of du, dv cancels.
//! A texel is inside when every r_i >= 0, and d = 1 - min_i r_i.
template <typename R>
struct EdgeRatios {
    R a[4], b[4], c[4]; //!< r_i(u, v) = a_i u + b_i v + c_i
    static constexpr R reach = 0; //!< only texels inside the quad count

    //! False for a quad too thin to have a centre away from its edges.
    bool build(const Quad_<R>& q) {
        for (int i = 0; i < 4; ++i) {
            const Vec2<R> p = q.p[i], e = q.p[(i + 1) & 3] - p;
            const R atCentre = cross(e, q.centre - p);
            if (!(std::abs(atCentre) > R(1e-6) * (std::abs(e.x) + std::abs(e.y)))) return false;
            a[i] = -e.y / atCentre;
            b[i] = e.x / atCentre;
            c[i] = (e.y * p.x - e.x * p.y) / atCentre;
        }
        return true;
    }

    void span(R v, R& lo, R& hi) const { edgeSpan(*this, v, lo, hi); }

    //! Eq. 3 at texel (u, v), d = 1 - min_i r_i.
    R weight(R u, R v, const WeightTable& profile) const {
        R r = a[0] * u + b[0] * v + c[0];
        for (int i = 1; i < 4; ++i) r = std::min(r, a[i] * u + b[i] * v + c[i]);
        return profile((float)std::min(std::max(R(1) - r, R(0)), R(1)));
    }

    void weightRow(R v, int u0, int stride, int n, const WeightTable& profile, R* w) const {
        weightRowOneByOne(*this, v, u0, stride, n, profile, w);
    }
};

//! The quad's cover of each texel's bilinear tent (1 - |du|)(1 - |dv|), so that
//! the weighted sum is the mean of the level's bilinear reconstruction over the
//! quad, the pixel's box integral: per edge a quadratic ramp over +-1 texel,
//! opposite edges as a slab, right also for a quad thinner than a texel
//! (docs/quality.md, "The tent cover").
template <typename R>
struct EdgeCoverage {
    R a[4], b[4], c[4]; //!< signed distance to edge i, positive inside: a_i u + b_i v + c_i
    R invCentre[4];     //!< 1 / (distance to edge i at the projected centre), for d
    static constexpr R reach = 1; //!< a tent reaches one texel beyond the quad

    //! False for a quad too thin to have a centre away from its edges. Edge i
    //! runs from corner i to corner i + 1; in float the four edges are the
    //! four lanes of a vector (FourD), on SCALAR four turns of the loop, the
    //! same operations.
    bool build(const Quad_<R>& q) {
#if HWY_TARGET != HWY_SCALAR
        if constexpr (std::is_same<R, float>::value) return buildFourLanes(q);
#endif
        for (int i = 0; i < 4; ++i) {
            const Vec2<R> p = q.p[i], e = q.p[(i + 1) & 3] - p;
            const R len2 = e.x * e.x + e.y * e.y, len = std::sqrt(len2);
            const R atCentre = e.x * (q.centre.y - p.y) - e.y * (q.centre.x - p.x);
            if (!(std::abs(atCentre) > R(1e-6) * len2)) return false;
            const R s = (atCentre > 0 ? R(1) : R(-1)) / len;
            a[i] = R(0) - s * e.y;
            b[i] = s * e.x;
            c[i] = s * (e.y * p.x - e.x * p.y);
            invCentre[i] = len / std::abs(atCentre);
        }
        return true;
    }

#if HWY_TARGET != HWY_SCALAR
    //! build() in float, the four edges at once.
    bool buildFourLanes(const Quad& q) {
        static_assert(sizeof(Quad::p) == 8 * sizeof(float), "corners are packed (x, y) pairs");
        const FourD d;
        FourV px, py;
        hn::LoadInterleaved2(d, &q.p[0].x, px, py);
        // Corner i + 1 in lane i: the corners rotated down by one lane.
        const FourV ex = hn::Sub(hn::CombineShiftRightBytes<sizeof(float)>(d, px, px), px);
        const FourV ey = hn::Sub(hn::CombineShiftRightBytes<sizeof(float)>(d, py, py), py);
        const FourV len2 = hn::Add(hn::Mul(ex, ex), hn::Mul(ey, ey)), len = hn::Sqrt(len2);
        const FourV atCentre = hn::Sub(hn::Mul(ex, hn::Sub(hn::Set(d, q.centre.y), py)),
                                       hn::Mul(ey, hn::Sub(hn::Set(d, q.centre.x), px)));
        const FourV absCentre = hn::Abs(atCentre);
        if (!hn::AllTrue(d, hn::Gt(absCentre, hn::Mul(hn::Set(d, 1e-6f), len2)))) return false;
        const FourV s = hn::Div(hn::IfThenElse(hn::Gt(atCentre, hn::Zero(d)), hn::Set(d, 1.0f), hn::Set(d, -1.0f)), len);
        hn::StoreU(hn::Sub(hn::Zero(d), hn::Mul(s, ey)), d, a);
        hn::StoreU(hn::Mul(s, ex), d, b);
        hn::StoreU(hn::Mul(s, hn::Sub(hn::Mul(ey, px), hn::Mul(ex, py))), d, c);
        hn::StoreU(hn::Div(len, absCentre), d, invCentre);
        return true;
    }
#endif

    void span(R v, R& lo, R& hi) const { edgeSpan(*this, v, lo, hi); }

    //! The tent's cover across the slab between opposite edges, from their
    //! distances clamped to [-1, 1]: the tent's integral up to distance t
    //! is 1/2 + t - t|t| / 2 (its quadratic ramp on either side), and the slab
    //! holds the sum of the two edges' covers less one.
    static R slab(R t, R tOpposite) {
        return std::max((t + tOpposite) - R(0.5) * (t * std::abs(t) + tOpposite * std::abs(tOpposite)), R(0));
    }

    //! The tent's share inside the quad times Eq. 3 at texel (u, v): the
    //! reference for weights().
    R weight(R u, R v, const WeightTable& profile) const {
        R t[4], r = 1;
        for (int i = 0; i < 4; ++i) {
            const R dist = a[i] * u + (b[i] * v + c[i]);
            t[i] = std::min(std::max(dist, R(-1)), R(1));
            r = std::min(r, dist * invCentre[i]);
        }
        const R d = std::min(std::max(R(1) - r, R(0)), R(1));
        return slab(t[0], t[2]) * slab(t[1], t[3]) * profile((float)d);
    }

    //! What weights() shares (float only): each edge's slope in u and 1 / its
    //! distance at the centre, one per vector, and after setRow(v) its
    //! distance at u = 0 on row v, each spread over a vector.
    struct Terms {
        BlockV a[4], invCentre[4], offset[4];
        const EdgeCoverage& edges;

        explicit Terms(const EdgeCoverage& e) : edges(e) {
            for (int i = 0; i < 4; ++i) {
                a[i] = hn::Set(BlockD(), e.a[i]);
                invCentre[i] = hn::Set(BlockD(), e.invCentre[i]);
            }
        }
        //! The four edges' b_i v + c_i in one vector of four (of one lane on
        //! SCALAR), each then spread over a vector.
        void setRow(float v) {
            const hn::CappedTag<float, 4> d4;
            float o[4];
            for (int i = 0; i < 4; i += (int)hn::Lanes(d4))
                hn::StoreU(hn::Add(hn::Mul(hn::LoadU(d4, edges.b + i), hn::Set(d4, v)), hn::LoadU(d4, edges.c + i)), d4,
                           o + i);
            for (int i = 0; i < 4; ++i) offset[i] = hn::Set(BlockD(), o[i]);
        }
    };

    //! weight() at the kBlockLanes texels u of a row, with its operations in
    //! its order: the same weights
    //! to the bit on a build without FMA (SSE4, SCALAR: tests/test_fast_paths.cpp),
    //! within a rounding per multiply-add where slab()'s fuse (AVX2, AVX3:
    //! tests/test_kernel_paths.cpp).
    //! kFlat: the profile is constant 1 (alpha = 0, the default), which
    //! needs no distance d and multiplies by exactly 1.
    //! au[e] is edge e's a_e u at the texels, which every row of a block
    //! shares, and offset[e] its b_e v + c_e on the row (Terms).
    template <bool kFlat>
    HWY_INLINE BlockV weights(const Terms& row, const BlockV* au, const WeightTable& profile) const {
        const BlockV dist[4] = {hn::Add(au[0], row.offset[0]), hn::Add(au[1], row.offset[1]),
                                hn::Add(au[2], row.offset[2]), hn::Add(au[3], row.offset[3])};
        return weightsAt<kFlat>(dist, row.invCentre, profile);
    }

    //! weights() from the four edges' distances at the texels and their
    //! invCentre, spread over the lanes where the lanes are a footprint's
    //! texels (weights()), each lane its own where they are pixels
    //! (pixel_lanes-inl.h).
    template <bool kFlat>
    static HWY_INLINE BlockV weightsAt(const BlockV* dist, const BlockV* invCentre, const WeightTable& profile) {
        const BlockD d;
        const BlockV one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f), zero = hn::Zero(d);
        BlockV t[4], r = one;
        for (int e = 0; e < 4; ++e) {
            t[e] = hn::Min(hn::Max(dist[e], hn::Set(d, -1.0f)), one);
            if (!kFlat) r = hn::Min(r, hn::Mul(dist[e], invCentre[e]));
        }
        // MulAdd and NegMulAdd fuse where the build has FMA (AVX2, AVX3) and
        // are slab()'s multiply and add elsewhere (docs/performance.md).
        const auto slab = [&](BlockV s, BlockV sOpposite) {
            const BlockV squares = hn::MulAdd(s, hn::Abs(s), hn::Mul(sOpposite, hn::Abs(sOpposite)));
            return hn::Max(hn::NegMulAdd(half, squares, hn::Add(s, sOpposite)), zero);
        };
        const BlockV cover = hn::Mul(slab(t[0], t[2]), slab(t[1], t[3]));
        if (kFlat) return cover;
        float dl[kBlockLanes];
        hn::StoreU(hn::Min(hn::Max(hn::Sub(one, r), zero), one), d, dl);
        for (int l = 0; l < kBlockLanes; ++l) dl[l] = profile(dl[l]);
        return hn::Mul(cover, hn::LoadU(d, dl));
    }

    //! weight() at the n texels u0, u0 + stride, ... of row v, into w (which
    //! has room for n rounded up to a multiple of kBlockLanes); in float
    //! kBlockLanes at a time.
    void weightRow(R v, int u0, int stride, int n, const WeightTable& profile, R* w) const {
        if constexpr (!std::is_same<R, float>::value) {
            weightRowOneByOne(*this, v, u0, stride, n, profile, w);
        } else {
            const hn::Rebind<int32_t, BlockD> di;
            Terms terms(*this);
            terms.setRow(v);
            const auto steps = hn::Mul(hn::Iota(di, 0), hn::Set(di, stride));
            for (int t = 0; t < n; t += kBlockLanes) {
                const BlockV u = hn::ConvertTo(BlockD(), hn::Add(hn::Set(di, u0 + t * stride), steps));
                const BlockV au[4] = {hn::Mul(terms.a[0], u), hn::Mul(terms.a[1], u), hn::Mul(terms.a[2], u),
                                      hn::Mul(terms.a[3], u)};
                hn::StoreU(weights<false>(terms, au, profile), BlockD(), w + t);
            }
        }
    }
};

MIPWARP_SIMD_END

#endif
