// FILTER_GAUSSIAN, the paper's filter: the quad scanned at one level (Eq. 1
// or the area rule), texels weighted by Eq. 3 through the edge functions of
// Eqs. 4-5 and normalised (Eq. 2); small footprints inside the level in
// blocks of texels, as many to a group as the build's vectors hold.
#include "block_sums-inl.h"
#include "edge_functions-inl.h"
#include "filter_setup.hpp"
#include "filter_gaussian_tables-inl.h"
#include "filters-inl.h"
#include "footprint_source.hpp"
#include "level_of_detail-inl.h"
#include "pixel_lanes-inl.h"
#include "reconstruction-inl.h"

#if defined(MIPWARP_FILTER_GAUSSIAN_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_FILTER_GAUSSIAN_INL_H
#undef MIPWARP_FILTER_GAUSSIAN_INL_H
#else
#define MIPWARP_FILTER_GAUSSIAN_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! The texels within `reach` of box b, columns [i0, i1] and rows [j0, j1]:
//! the ceiling of the low ends and the floor of the high ones, as -ceil(-x);
//! in float in one vector of four (FourD), but on SCALAR. The classifier
//! keeps a filtered box within kFar texels of the source
//! (footprint_classifier.cpp), far inside int's range, where Highway's
//! conversion and the scalar cast agree.
template <typename R>
inline void texelBounds(const Box_<R>& b, R reach, int& i0, int& i1, int& j0, int& j1) {
#if HWY_TARGET != HWY_SCALAR
    if constexpr (std::is_same<R, float>::value) {
        static_assert(sizeof(Box) == 4 * sizeof(float), "lo and hi are packed (x, y) pairs");
        const FourD d;
        const FourV corners = hn::LoadU(d, &b.lo.x), r = hn::Set(d, reach);
        // (lo.x - reach, lo.y - reach, -(hi.x + reach), -(hi.y + reach))
        const FourV ends = hn::ConcatUpperLower(d, hn::Neg(hn::Add(corners, r)), hn::Sub(corners, r));
        const hn::RebindToSigned<FourD> di;
        int bounds[4];
        hn::StoreU(hn::ConvertTo(di, hn::Ceil(ends)), di, bounds);
        i0 = bounds[0], j0 = bounds[1], i1 = -bounds[2], j1 = -bounds[3];
        return;
    }
#endif
    i0 = (int)std::ceil(b.lo.x - reach), j0 = (int)std::ceil(b.lo.y - reach);
    i1 = (int)std::floor(b.hi.x + reach), j1 = (int)std::floor(b.hi.y + reach);
}

template <typename T, int CN>
class Filters<T, CN>::GaussianFilter : public LaneHooks<T, CN, GaussianFilter> {
public:
    //! Below a texel per pixel the driver hands over to interpolation, so that
    //! a 1:1 warp reproduces the source (the tent cover would blur it).
    static constexpr bool kHandover = true;

    GaussianFilter(const Texture<T, CN>& tex, const FilterSetup& setup)
        : tex_(tex), weights_(setup.distanceWeights), texels_(setup.params.texels),
          paperLod_(setup.params.lod == LOD_PAPER), maxSide_(maxSideOf(texels_)),
          budget_(4.0 * texels_ + 8.0 * maxSide_ + 9.0), flat_(weights_.flat()),
          linear_(setup.bilinearPartner()), tables_(phaseTablesFor(tex, setup, maxSide_)) {}

    //! The row-kernel hook (WarpRows): an affine call's 8-bit pixels from its
    //! phase tables where it has them (filter_gaussian_tables-inl.h): those
    //! whose windows the padded level holds, past the source's edge too,
    //! where the margin is the extended image the exact filter reads
    //! (padded_levels.hpp); under BORDER_TRANSPARENT, which leaves a pixel
    //! whose centre is outside, those whose footprints lie inside.
    Range shadeRun(const FootprintSource& footprints, int y, Range xs, T* out) const {
        if constexpr (std::is_same<T, uchar>::value) {
            if (tables_)
                return tables_->shade(y, tex_.borderMode() == BORDER_TRANSPARENT ? footprints.projectiveRun(y, xs).xs : xs,
                                      out);
        }
        return Range(xs.start, xs.start);
    }

    void apply(const Quad_<R>& footprint, WT* out) const { filter(footprint, true, out); }
    //! apply() through the general row scan alone: the reference that the
    //! block kernel is tested against.
    void applyByRows(const Quad_<R>& footprint, WT* out) const { filter(footprint, false, out); }

    //! The level that `footprint` is read at, not clamped to the pyramid.
    static int levelRead(const Quad_<R>& footprint, const FilterSetup& setup) {
        return lodOf(footprint, boundingBox(footprint), setup.params.lod == LOD_PAPER, setup.params.texels);
    }

private:
    //! The longest bounding-box side scanned texel by texel for a budget of `texels`.
    static float maxSideOf(int texels) { return std::max((float)texels, 2.0f * std::sqrt((float)texels)); }

    //! Eq. 1 (LOD_PAPER) or the area rule of the quad with bounding box box0.
    static int lodOf(const Quad_<R>& footprint, const Box_<R>& box0, bool paperLod, int texels) {
        return paperLod ? lodPaper(box0, texels) : lodArea(quadArea(footprint), box0, texels, maxSideOf(texels));
    }

    void filter(const Quad_<R>& footprint, bool blocks, WT* out) const {
        const Box_<R> box0 = boundingBox(footprint);
        const int k = levelOf(lodOf(footprint, box0, paperLod_, texels_), tex_.top());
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
        bilinear(tex_, k, q.centre.x, q.centre.y, out);
    }

    //! Eq. 2 over the texels of level k within edges.reach of the quad.
    template <class Edges>
    void scan(const Edges& edges, const Quad_<R>& q, const Box_<R>& box, int k, bool blocks, WT* out) const {
        // Bounded work whatever the quad: a box wider than maxSide_ is read
        // every stride-th texel, a quad holding more than budget_ texels is
        // thinned to about budget_ (docs/derivations.md).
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
            if (blocks && stride == 1 && boxTexels <= budget_ && i1 - i0 < kMaxColumns &&
                tex_.readable(k, i0, blockEnd(i0, i1), j0, j1)) {
                Accumulator<T, CN> acc;
                acc.relativeTo(tex_.row(k, j0) + i0 * CN, tex_.borderValue());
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

    //! The texels [i0, i1] x [j0, j1] of level k in groups of kBlockLanes,
    //! with no span per row and no border: the caller checked that the
    //! block, i1 rounded up to whole groups (at most kMaxColumns texels), lies
    //! inside the level or its margin (blockEnd). Weights past i1 are set to 0, so the
    //! texels they belong to add nothing. The products a_e u and the mask past
    //! i1 are the same on every row, so they are computed once per group: the
    //! kernel is bound by the vector units' throughput. Float geometry only.
    template <bool kFlat>
    void scanBlocks(const EdgeCoverage<float>& edges, int k, int i0, int i1, int j0, int j1,
                    Accumulator<T, CN>& acc) const {
        const BlockD d;
        EdgeCoverage<float>::Terms terms(edges);
        const int groups = (i1 - i0) / kBlockLanes + 1;
        BlockV au[kMaxGroups][4], inside[kMaxGroups];
        BlockV u = hn::ConvertTo(d, hn::Iota(hn::Rebind<int32_t, BlockD>(), i0));
        for (int g = 0; g < groups; ++g, u = hn::Add(u, hn::Set(d, (float)kBlockLanes))) {
            for (int e = 0; e < 4; ++e) au[g][e] = hn::Mul(terms.a[e], u);
            inside[g] = hn::VecFromMask(d, hn::Le(u, hn::Set(d, (float)i1)));
        }
        BlockSum<T, CN> sum(acc);
        for (int j = j0; j <= j1; ++j) {
            terms.setRow((float)j);
            const T* texels = tex_.row(k, j) + i0 * CN;
            for (int g = 0; g < groups; ++g)
                sum.add(texels + kBlockLanes * g * CN,
                        hn::And(edges.weights<kFlat>(terms, au[g], weights_), inside[g]));
        }
        sum.addTo(acc);
    }

    //! The widest block scanBlocks takes, in texels, and in groups;
    //! wider boxes (footprints thin and long at their level) take the row scan.
    static constexpr int kMaxColumns = 16;
    static constexpr int kMaxGroups = (kMaxColumns + kBlockLanes - 1) / kBlockLanes;

    //! The column after the whole groups that scanBlocks reads for columns
    //! [i0, i1], which Texture::readable takes as the last one read.
    static int blockEnd(int i0, int i1) { return i0 + kBlockLanes * ((i1 - i0) / kBlockLanes + 1); }

    friend class LaneHooks<T, CN, GaussianFilter>;
    //! LaneHooks: 8-bit pixels under LOD_AREA go to the lanes (filterLanes).
    bool takesLanes() const { return !paperLod_; }
    //! filterLanes of up to kLanes pixels, for LaneHooks.
    auto group() const {
        return [this](const LaneQuads& lanes, const LanePlains<CN>& plains, int n, WT* values, uchar* done) {
            const LaneLimits limits{texels_, maxSide_, budget_};
            if (flat_) filterLanes<true>(tex_, limits, weights_, lanes, plains, n, values, done);
            else filterLanes<false>(tex_, limits, weights_, lanes, plains, n, values, done);
        };
    }

    void finish(const Accumulator<T, CN>& acc, const Quad_<R>& q, int k, WT* out) const {
        // No texel centre inside a thin quad (LOD_PAPER): reconstruct at the projected centre.
        if (!(acc.total() > 0)) return bilinear(tex_, k, q.centre.x, q.centre.y, out);
        acc.result(tex_.borderValue(), out);
    }

    static constexpr int kRowChunk = 64; //!< weights computed ahead of the texels of a row, a multiple of 4

    const Texture<T, CN>& tex_;
    const WeightTable& weights_;
    int texels_;
    bool paperLod_;
    float maxSide_; //!< longest bounding-box side scanned texel by texel
    //! Texels a convex quad below the top level may hold at stride 1, under
    //! either lod (a lattice-point bound, docs/derivations.md).
    double budget_;
    bool flat_; //!< alpha = 0: Eq. 3 weighs every texel 1
    bool linear_; //!< the hand-over's partner is the lanes' bilinear (FilterSetup::bilinearPartner)
    std::unique_ptr<const PhaseTableRows<CN>> tables_; //!< an affine call's, where it has them
};

MIPWARP_SIMD_END

#endif
