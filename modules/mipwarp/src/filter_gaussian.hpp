// FILTER_GAUSSIAN: the paper's filter. The quad is scanned at one level, texels
// are weighted by W = exp(-a d) (Eq. 3) and the sum is normalised (Eq. 2); d
// comes from the edge functions of Eqs. 4-5. Under LOD_PAPER a texel counts
// when its centre lies inside the quad (the paper exactly); under LOD_AREA it
// also weighs by how much of the level's bilinear reconstruction around it the
// quad covers (EdgeCoverage), which is what the pixel's box integral asks for.
#ifndef MIPWARP_FILTER_GAUSSIAN_HPP
#define MIPWARP_FILTER_GAUSSIAN_HPP

#include "filter_setup.hpp"
#include "footprint.hpp"
#include "texture.hpp"

namespace cv {
namespace mipwarp {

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

    //! Narrows [lo, hi] to the u where row v lies inside all four edges.
    void span(R v, R& lo, R& hi) const {
        for (int i = 0; i < 4; ++i) {
            const R t = b[i] * v + c[i];
            if (a[i] > 0) lo = std::max(lo, -t / a[i]);
            else if (a[i] < 0) hi = std::min(hi, -t / a[i]);
            else if (t < 0) hi = lo - 1;
        }
    }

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
//! quad: the box integral that defines a pixel, and in the limit of a point,
//! bilinear interpolation itself. Across an edge the tent's integral is a
//! quadratic ramp over +-1 texel (the tent's spread, matched in variance for an
//! edge at any angle); opposite edges combine as a slab, c_0 + c_2 - 1, which
//! stays right for a quad thinner than a texel. So a thin footprint reads the
//! texels it passes between instead of none, and the level can follow the
//! quad's area rather than its longest side.
template <typename R>
struct EdgeCoverage {
    R a[4], b[4], c[4]; //!< signed distance to edge i, positive inside: a_i u + b_i v + c_i
    R invCentre[4];     //!< 1 / (distance to edge i at the projected centre), for d
    static constexpr R reach = 1; //!< a tent reaches one texel beyond the quad

    //! False for a quad too thin to have a centre away from its edges. Edge i
    //! runs from corner i to corner i + 1; in float the four edges are the
    //! four lanes of a vector.
    bool build(const Quad_<R>& q) {
        if constexpr (!std::is_same<R, float>::value) {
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
        } else {
            return buildFourLanes(q);
        }
    }

    //! build() in float, the four edges at once.
    bool buildFourLanes(const Quad& q) {
        static_assert(sizeof(Quad::p) == 8 * sizeof(float), "corners are packed (x, y) pairs");
        v_float32x4 px, py;
        v_load_deinterleave(&q.p[0].x, px, py);
        const v_float32x4 ex = v_extract<1>(px, px) - px, ey = v_extract<1>(py, py) - py;
        const v_float32x4 len2 = ex * ex + ey * ey, len = v_sqrt(len2);
        const v_float32x4 atCentre = ex * (v_setall_f32(q.centre.y) - py) - ey * (v_setall_f32(q.centre.x) - px);
        const v_float32x4 absCentre = v_abs(atCentre);
        if (!v_check_all(absCentre > v_setall_f32(1e-6f) * len2)) return false;
        const v_float32x4 s = v_select(atCentre > v_setzero_f32(), v_setall_f32(1.0f), v_setall_f32(-1.0f)) / len;
        v_store(a, v_setzero_f32() - s * ey);
        v_store(b, s * ex);
        v_store(c, s * (ey * px - ex * py));
        v_store(invCentre, len / absCentre);
        return true;
    }

    //! Narrows [lo, hi] to the u where row v is within `reach` of all four edges.
    void span(R v, R& lo, R& hi) const {
        for (int i = 0; i < 4; ++i) {
            const R t = b[i] * v + c[i] + reach;
            if (a[i] > 0) lo = std::max(lo, -t / a[i]);
            else if (a[i] < 0) hi = std::min(hi, -t / a[i]);
            else if (t < 0) hi = lo - 1;
        }
    }

    //! The tent's cover across the slab between opposite edges, from their
    //! distances clamped to [-1, 1]: the tent's integral up to distance t
    //! is 1/2 + t - t|t| / 2 (its quadratic ramp on either side), and the slab
    //! holds the sum of the two edges' covers less one.
    static R slab(R t, R tOpposite) {
        return std::max((t + tOpposite) - R(0.5) * (t * std::abs(t) + tOpposite * std::abs(tOpposite)), R(0));
    }

    //! The tent's share inside the quad times Eq. 3 at texel (u, v): the
    //! reference for weight4().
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

    //! What weight4() shares (float only): each edge's slope in u and 1 / its
    //! distance at the centre, one per vector, and after setRow(v) its distance
    //! at u = 0 on row v (the four at once, each then spread over a vector).
    struct Terms {
        v_float32x4 a[4], invCentre[4], offset[4], b, c;

        explicit Terms(const EdgeCoverage& edges) : b(v_load(edges.b)), c(v_load(edges.c)) {
            for (int e = 0; e < 4; ++e) {
                a[e] = v_setall_f32(edges.a[e]);
                invCentre[e] = v_setall_f32(edges.invCentre[e]);
            }
        }
        void setRow(float v) {
            const v_float32x4 o = b * v_setall_f32(v) + c;
            offset[0] = v_broadcast_element<0>(o);
            offset[1] = v_broadcast_element<1>(o);
            offset[2] = v_broadcast_element<2>(o);
            offset[3] = v_broadcast_element<3>(o);
        }
    };

    //! weight() at the four texels u of a row, with its operations in its
    //! order, so the same weights to the bit (tests/test_fast_paths.cpp).
    //! kFlat: the profile is constant 1 (alpha = 0, the default), which
    //! needs no distance d and multiplies by exactly 1.
    //! au[e] is edge e's a_e u at the four texels, which every row of a block
    //! shares.
    template <bool kFlat>
    CV_ALWAYS_INLINE v_float32x4 weight4(const Terms& row, const v_float32x4* au, const WeightTable& profile) const {
        const v_float32x4 one = v_setall_f32(1.0f), half = v_setall_f32(0.5f), zero = v_setzero_f32();
        v_float32x4 t[4], r = one;
        for (int e = 0; e < 4; ++e) {
            const v_float32x4 dist = au[e] + row.offset[e];
            t[e] = v_min(v_max(dist, v_setall_f32(-1.0f)), one);
            if (!kFlat) r = v_min(r, dist * row.invCentre[e]);
        }
        const auto slab = [&](v_float32x4 s, v_float32x4 sOpposite) {
            return v_max((s + sOpposite) - half * (s * v_abs(s) + sOpposite * v_abs(sOpposite)), zero);
        };
        const v_float32x4 cover = slab(t[0], t[2]) * slab(t[1], t[3]);
        if (kFlat) return cover;
        float d[4];
        v_store(d, v_min(v_max(one - r, zero), one));
        return cover * v_float32x4(profile(d[0]), profile(d[1]), profile(d[2]), profile(d[3]));
    }

    //! weight() at the n texels u0, u0 + stride, ... of row v, into w (which
    //! has room for n rounded up to a multiple of 4); in float four at a time.
    void weightRow(R v, int u0, int stride, int n, const WeightTable& profile, R* w) const {
        if constexpr (!std::is_same<R, float>::value) {
            weightRowOneByOne(*this, v, u0, stride, n, profile, w);
        } else {
            Terms terms(*this);
            terms.setRow(v);
            const v_int32x4 steps(0, stride, 2 * stride, 3 * stride);
            for (int t = 0; t < n; t += 4) {
                const v_float32x4 u = v_cvt_f32(v_setall_s32(u0 + t * stride) + steps);
                const v_float32x4 au[4] = {terms.a[0] * u, terms.a[1] * u, terms.a[2] * u, terms.a[3] * u};
                v_store(w + t, weight4<false>(terms, au, profile));
            }
        }
    }
};

//! The texels within `reach` of box b, columns [i0, i1] and rows [j0, j1]:
//! the ceiling of the low ends and the floor of the high ones, as -ceil(-x);
//! in float in one vector.
template <typename R>
inline void texelBounds(const Box_<R>& b, R reach, int& i0, int& i1, int& j0, int& j1) {
    if constexpr (!std::is_same<R, float>::value) {
        i0 = (int)std::ceil(b.lo.x - reach), j0 = (int)std::ceil(b.lo.y - reach);
        i1 = (int)std::floor(b.hi.x + reach), j1 = (int)std::floor(b.hi.y + reach);
    } else {
        int bounds[4];
        v_store(bounds, v_ceil(v_float32x4(b.lo.x - reach, b.lo.y - reach, -(b.hi.x + reach), -(b.hi.y + reach))));
        i0 = bounds[0], j0 = bounds[1], i1 = -bounds[2], j1 = -bounds[3];
    }
}

template <typename T, int CN>
class GaussianFilter {
public:
    using WT = WorkType<T>;
    using R = WT; //!< the geometry's precision
    //! Below a texel per pixel the driver hands over to interpolation, so that
    //! a warp that neither shrinks nor enlarges reproduces the source exactly
    //! (the tent cover would blur it by the box integral of the bilinear tent).
    static constexpr bool kHandover = true;

    GaussianFilter(const Texture<T, CN>& tex, const FilterSetup& setup)
        : tex_(tex), weights_(setup.distanceWeights), texels_(setup.params.texels),
          paperLod_(setup.params.lod == LOD_PAPER),
          maxSide_(std::max((float)texels_, 2.0f * std::sqrt((float)texels_))),
          budget_(4.0 * texels_ + 8.0 * maxSide_ + 9.0), flat_(weights_.flat()) {}

    void apply(const Quad_<R>& footprint, WT* out) const { filter(footprint, true, out); }
    //! apply() through the general row scan alone: the reference that the
    //! block kernel is tested against.
    void applyByRows(const Quad_<R>& footprint, WT* out) const { filter(footprint, false, out); }

private:
    void filter(const Quad_<R>& footprint, bool blocks, WT* out) const {
        const Box_<R> box0 = boundingBox(footprint);
        const int lambda = paperLod_ ? lodPaper(box0, texels_) : lodArea(quadArea(footprint), box0, texels_, maxSide_);
        const int k = std::min(std::max(lambda, 0), tex_.top());
        // Level 0 reads the footprint where it lies: a copy's narrow stores
        // would stall the wide loads that build() makes of it.
        Quad_<R> atLevel;
        if (k > 0) atLevel = quadAtLevel(footprint, k);
        const Quad_<R>& q = k > 0 ? atLevel : footprint;
        const Box_<R> box = k > 0 ? boxAtLevel(box0, k) : box0;
        if (paperLod_) {
            EdgeRatios<R> edges;
            if (edges.build(q)) return scan(edges, q, box, k, blocks, out);
        } else {
            EdgeCoverage<R> edges;
            if (edges.build(q)) return scan(edges, q, box, k, blocks, out);
        }
        tex_.bilinear(k, q.centre.x, q.centre.y, out);
    }

    //! Eq. 2 over the texels of level k within edges.reach of the quad.
    template <class Edges>
    void scan(const Edges& edges, const Quad_<R>& q, const Box_<R>& box, int k, bool blocks, WT* out) const {
        // Bounded work whatever the quad. A footprint larger than the whole
        // texture, which the top level cannot shrink enough, is scanned every
        // stride-th row and column, so at most maxSide_ + 1 rows of at most
        // maxSide_ + 1 texels; and a quad holding more than budget_ texels at
        // that stride (larger still, or one that folds over itself as remap's
        // can, whose edges then bound far more than its area) is thinned until
        // it holds about budget_. Below the top level a convex quad is within
        // both bounds at stride 1 (see budget_).
        const float side = (float)std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
        int i0, i1, j0, j1;
        texelBounds(box, edges.reach, i0, i1, j0, j1);
        // (Divisions only for the rare footprint wider than maxSide_.)
        int stride = side > maxSide_ ? (int)std::ceil(side / maxSide_) : 1;
        const double boxTexels = stride == 1 ? (double)(j1 - j0 + 1) * (double)(i1 - i0 + 1)
                                             : (double)((j1 - j0) / stride + 1) * ((i1 - i0) / stride + 1);
        if constexpr (std::is_same<Edges, EdgeCoverage<float>>::value) {
            // The common footprint: small and inside the level, read in blocks,
            // relative to the block's first texel.
            if (blocks && stride == 1 && boxTexels <= budget_ && i1 - i0 < 4 * kMaxGroups &&
                tex_.interior(k, i0, blockEnd(i0, i1), j0, j1)) {
                Accumulator<T, CN> acc;
                acc.relativeTo(tex_.level(k).template ptr<T>(j0) + i0 * CN, tex_.borderValue());
                if (flat_) scanBlocks<true>(edges, k, i0, i1, j0, j1, acc);
                else scanBlocks<false>(edges, k, i0, i1, j0, j1, acc);
                return finish(acc, q, k, out);
            }
        }
        Accumulator<T, CN> acc = tex_.accumulatorAt(k, cvRound(q.centre.x), cvRound(q.centre.y));
        const auto forEachSpan = [&](int stride, auto&& visit) {
            for (int j = j0; j <= j1; j += stride) {
                R lo = box.lo.x - edges.reach, hi = box.hi.x + edges.reach;
                edges.span((R)j, lo, hi);
                if (!(lo <= hi)) continue; // also keeps the casts below inside the box
                const int from = (int)std::ceil(lo), to = (int)std::floor(hi);
                if (from <= to) visit(j, from, to);
            }
        };
        // Counting needs a pass over the rows; a box that cannot hold more than
        // budget_ texels at this stride (the common, small footprint) skips it.
        if (j1 >= j0 && boxTexels > budget_) {
            double inside = 0;
            forEachSpan(stride, [&](int, int from, int to) { inside += (to - from) / stride + 1; });
            if (inside > budget_) stride *= (int)std::ceil(std::sqrt(inside / budget_));
        }
        forEachSpan(stride, [&](int j, int from, int to) {
            // The row's weights first, a chunk at a time, then its texels.
            for (int c0 = from; c0 <= to; c0 += kRowChunk * stride) {
                const int c1 = std::min(to, c0 + (kRowChunk - 1) * stride);
                R w[kRowChunk];
                edges.weightRow((R)j, c0, stride, (c1 - c0) / stride + 1, weights_, w);
                int t = 0;
                tex_.scanRow(k, j, c0, c1, stride, [&](int, const T* texel) { acc.add(texel, (WT)w[t++]); });
            }
        });
        finish(acc, q, k, out);
    }

    //! The texels [i0, i1] x [j0, j1] of level k four at a time, with no span
    //! per row and no border: the caller checked that the block, i1 rounded
    //! up to whole groups of four (at most kMaxGroups), lies inside the level
    //! (blockEnd). Weights past i1 are set to 0, so the texels they belong to
    //! add nothing. The products a_e u and the mask past i1 are the same on
    //! every row, so they are computed once per group: the kernel is bound by
    //! the vector units' throughput. Float geometry only.
    template <bool kFlat>
    void scanBlocks(const EdgeCoverage<float>& edges, int k, int i0, int i1, int j0, int j1,
                    Accumulator<T, CN>& acc) const {
        const Mat& level = tex_.level(k);
        EdgeCoverage<float>::Terms terms(edges);
        const int groups = (i1 - i0) / 4 + 1;
        v_float32x4 au[kMaxGroups][4], inside[kMaxGroups];
        v_float32x4 u = v_cvt_f32(v_setall_s32(i0) + v_int32x4(0, 1, 2, 3));
        for (int g = 0; g < groups; ++g, u = u + v_setall_f32(4.0f)) {
            for (int e = 0; e < 4; ++e) au[g][e] = terms.a[e] * u;
            inside[g] = u <= v_setall_f32((float)i1);
        }
        BlockSum<T, CN> sum(acc);
        for (int j = j0; j <= j1; ++j) {
            terms.setRow((float)j);
            const T* texels = level.ptr<T>(j) + i0 * CN;
            for (int g = 0; g < groups; ++g)
                sum.add(texels + 4 * g * CN, edges.weight4<kFlat>(terms, au[g], weights_) & inside[g]);
        }
        sum.addTo(acc);
    }

    //! The widest block scanBlocks takes, in groups of four texels; wider
    //! boxes (footprints thin and long at their level) take the row scan.
    static constexpr int kMaxGroups = 4;

    //! The last column that scanBlocks reads whole for columns [i0, i1]
    //! (whole groups of four), and one more for the 3-channel BlockSum's 4
    //! bytes past the last group: Texture::interior adds the next texel.
    static int blockEnd(int i0, int i1) { return i0 + 4 * ((i1 - i0) / 4) + 4; }

    void finish(const Accumulator<T, CN>& acc, const Quad_<R>& q, int k, WT* out) const {
        // No texel centre inside a thin quad (LOD_PAPER): reconstruct at the projected centre.
        if (!(acc.total() > 0)) return tex_.bilinear(k, q.centre.x, q.centre.y, out);
        acc.result(tex_.borderValue(), out);
    }

    static constexpr int kRowChunk = 64; //!< weights computed ahead of the texels of a row, a multiple of 4

    const Texture<T, CN>& tex_;
    const WeightTable& weights_;
    int texels_;
    bool paperLod_;
    float maxSide_; //!< longest bounding-box side scanned texel by texel
    //! Texels a quad may hold at stride 1. A convex region holds at most its
    //! area + perimeter / 2 + 1 lattice points. LOD_PAPER keeps a side of
    //! 2 sqrt(texels_), so 4 texels_ + 4 sqrt(texels_) + 1 points; LOD_AREA
    //! keeps the area under texels_ and a side under maxSide_, and the tents'
    //! reach of one texel grows that to at most texels_ + 4 maxSide_ + 4 with a
    //! perimeter of 4 maxSide_ + 8, so texels_ + 6 maxSide_ + 9 points.
    double budget_;
    bool flat_; //!< alpha = 0: Eq. 3 weighs every texel 1
};

} // namespace mipwarp
} // namespace cv

#endif
