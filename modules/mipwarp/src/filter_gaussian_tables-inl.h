// FILTER_GAUSSIAN's default (LOD_AREA, alpha 0) for an affine map from phase
// tables: every footprint is the same parallelogram at the one level the call
// reads, so a texel's weight (the quad's cover of its bilinear tent, Eq. 2
// normalised) depends only on the centre's sub-texel phase. The weights of a
// fixed window are tabulated once per call, in 14-bit fixed point summing to
// 2^14 at every phase (as OpenCV's cubic and Lanczos warps do their 32 x 32
// phases), and each 8-bit pixel is a fixed-tap integer sum, the same on every
// build (integers do not round). In the hand-over band the filter's share is
// blended into OpenCV's pixel already in the destination (the WarpPlan's
// region), in the same fixed point (docs/derivations.md, "Phase tables").
#include "edge_functions-inl.h"
#include "filter_setup.hpp"
#include "footprint_areas.hpp"
#include "footprint_source.hpp"
#include "level_access-inl.h"
#include "level_of_detail-inl.h"

#include <memory>
#include <vector>

#if defined(MIPWARP_FILTER_GAUSSIAN_TABLES_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_FILTER_GAUSSIAN_TABLES_INL_H
#undef MIPWARP_FILTER_GAUSSIAN_TABLES_INL_H
#else
#define MIPWARP_FILTER_GAUSSIAN_TABLES_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! Phase tables' constants. A centre is kept, as OpenCV's warpAffine keeps it,
//! in units of 1/1024 texel, with half a phase added, so that its top
//! kPhaseBits fraction bits pick the nearest phase.
struct PhaseGrid {
    static constexpr int kCoordinateBits = 10;                     //!< OpenCV's AB_BITS
    static constexpr int kPhaseBits = 6;                           //!< 64 phases per axis (docs/derivations.md)
    static constexpr int kPhases = 1 << kPhaseBits;
    static constexpr int kPhaseShift = kCoordinateBits - kPhaseBits; //!< coordinate bits below a phase
    static constexpr int kDelta = 1 << (kPhaseShift - 1);          //!< half a phase
    static constexpr int kWeightBits = 14;                         //!< the weights of a phase sum to 2^14
    static constexpr int kLanesPerChunk = 16;                      //!< bytes of a window row per chunk
    static constexpr int kMaxChunks = 4;                           //!< window rows of at most 64 bytes
    static constexpr int kMaxRows = 16;

    //! The centre's offset from its texel that phase q stands for: the
    //! middle of the coordinates that fall on it.
    static double phaseCentre(int q) {
        return (double)(q * (1 << kPhaseShift) + (1 << kPhaseShift) / 2 - kDelta) / (1 << kCoordinateBits);
    }
};

//! The default filter's 8-bit pixels of a row's projective run under an
//! affine map, from the call's phase tables (built in the constructor, once
//! per call, before the row bands).
template <int CN>
class PhaseTableRows {
public:
    //! The tables for the footprint of `toSource` at level k of `tex`;
    //! `bandShare`, in (0, 1], the filter's share where the pixels are in the
    //! hand-over band, else 1: the rest is OpenCV's pixel already in the
    //! destination (partnerUnits_). valid() is false where the window is too
    //! wide for the kernel.
    PhaseTableRows(const Texture<uchar, CN>& tex, const glm::dmat3& toSource, int k, double bandShare)
        : tex_(tex), k_(k), partnerUnits_(cvRound((1 - bandShare) * (1 << PhaseGrid::kWeightBits))) {
        // The level's map: level-0 point u is (u + 1/2) 2^-k - 1/2 there.
        const double s = levelScale(k);
        for (int axis = 0; axis < 2; ++axis) {
            perX_[axis] = toSource[0][axis] * s * (1 << PhaseGrid::kCoordinateBits);
            perY_[axis] = toSource[1][axis] * s;
            // (Level 0 takes the offset as it is, as OpenCV does.)
            offset_[axis] = k > 0 ? (toSource[2][axis] + 0.5) * s - 0.5 : toSource[2][axis];
        }
        // Texels within a tent of the footprint's box at some phase.
        int lo[2], hi[2];
        for (int axis = 0; axis < 2; ++axis) {
            const double half = 0.5 * s * (std::abs(toSource[0][axis]) + std::abs(toSource[1][axis]));
            lo[axis] = (int)std::floor(PhaseGrid::phaseCentre(0) - half - 1) + 1;
            hi[axis] = (int)std::ceil(PhaseGrid::phaseCentre(PhaseGrid::kPhases - 1) + half + 1) - 1;
        }
        first_ = Point(lo[0], lo[1]);
        columns_ = hi[0] - lo[0] + 1;
        rows_ = hi[1] - lo[1] + 1;
        chunks_ = (columns_ * CN + PhaseGrid::kLanesPerChunk - 1) / PhaseGrid::kLanesPerChunk;
        if (chunks_ > PhaseGrid::kMaxChunks || rows_ > PhaseGrid::kMaxRows) return;
        lanes_ = chunks_ * PhaseGrid::kLanesPerChunk;
        stride_ = std::max(columns_, lanes_ / CN);
        build(affineFootprint<float>(toSource, s));
    }

    bool valid() const { return !weights_.empty(); }

    //! Shades the pixels of `xs` (a projective run of row y) whose windows
    //! lie inside the level, and returns them: a run, since the window's
    //! corner moves monotonically along the row.
    Range shade(int y, Range xs, uchar* out) const {
        if (xs.empty()) return xs;
        // Each pixel's centre as OpenCV's warpAffine computes it: the row's
        // part and the column's rounded apart, in 1/1024 texel.
        int rowPart[2];
        for (int axis = 0; axis < 2; ++axis)
            rowPart[axis] =
                cvRound((perY_[axis] * y + offset_[axis]) * (1 << PhaseGrid::kCoordinateBits)) + PhaseGrid::kDelta;
        const auto centreOf = [&](int x, int axis) { return rowPart[axis] + cvRound(perX_[axis] * x); };
        const auto readable = [&](int x) {
            const int i0 = (centreOf(x, 0) >> PhaseGrid::kCoordinateBits) + first_.x;
            const int j0 = (centreOf(x, 1) >> PhaseGrid::kCoordinateBits) + first_.y;
            return tex_.readable(k_, i0, i0 + (lanes_ - 1) / CN, j0, j0 + rows_ - 1);
        };
        Range run = xs;
        while (!run.empty() && !readable(run.start)) ++run.start;
        while (!run.empty() && !readable(run.end - 1)) --run.end;
        // The window's width in vectors, a constant of the pixel loop.
        const auto pixels = [&](auto chunks) {
            constexpr int kChunks = decltype(chunks)::value;
            const Expansion<kChunks> expansion;
            for (int x = run.start; x < run.end; ++x)
                pixel<kChunks>(expansion, centreOf(x, 0), centreOf(x, 1), out + x * CN);
        };
        switch (chunks_) {
        case 1: pixels(std::integral_constant<int, 1>()); break;
        case 2: pixels(std::integral_constant<int, 2>()); break;
        case 3: pixels(std::integral_constant<int, 3>()); break;
        default: pixels(std::integral_constant<int, 4>()); break;
        }
        return run;
    }

private:
    using D32 = hn::CappedTag<int32_t, PhaseGrid::kLanesPerChunk>;
    using V32 = hn::Vec<D32>;
    static constexpr int kStep = (int)hn::MaxLanes(D32());
    //! Weights read past a row's by its vectors at most: lanes the sum leaves out.
    static constexpr int kSlack = PhaseGrid::kMaxChunks * PhaseGrid::kLanesPerChunk + kStep;

    //! How a window row's vectors of lanes (texel, channel) take their
    //! weights from the row's per-texel weights: vector g reads them from
    //! texel first(g) on and repeats each for its CN channels (indices).
    template <int kChunks>
    struct Expansion {
        static constexpr int kVectors = kChunks * PhaseGrid::kLanesPerChunk / kStep;
        decltype(hn::SetTableIndices(D32(), (const int32_t*)nullptr)) indices[kVectors];
        static constexpr int first(int g) { return g * kStep / CN; }
        Expansion() {
            for (int g = 0; g < kVectors; ++g) {
                int32_t lanes[kStep];
                for (int l = 0; l < kStep; ++l) lanes[l] = (g * kStep + l) / CN - first(g);
                indices[g] = hn::SetTableIndices(D32(), lanes);
            }
        }
    };

    //! One pixel from its centre (u, v) in 1/1024 texel of the level: the
    //! window's texels times its phase's weights, lanes = (texel, channel),
    //! kChunks of 16 lanes to a row of the window.
    template <int kChunks>
    HWY_INLINE void pixel(const Expansion<kChunks>& expansion, int u, int v, uchar* out) const {
        const D32 d;
        const hn::Rebind<uint8_t, D32> d8;
        const hn::Rebind<int16_t, D32> d16;
        constexpr int kVectors = Expansion<kChunks>::kVectors, kLanes = kChunks * PhaseGrid::kLanesPerChunk;
        const int phase = (((v >> PhaseGrid::kPhaseShift) & (PhaseGrid::kPhases - 1)) << PhaseGrid::kPhaseBits) |
                          ((u >> PhaseGrid::kPhaseShift) & (PhaseGrid::kPhases - 1));
        const int16_t* w = weights_.data() + (size_t)phase * rows_ * stride_;
        const int i0 = (u >> PhaseGrid::kCoordinateBits) + first_.x, j0 = (v >> PhaseGrid::kCoordinateBits) + first_.y;
        V32 acc[kVectors];
        for (int g = 0; g < kVectors; ++g) acc[g] = hn::Zero(d);
        for (int r = 0; r < rows_; ++r, w += stride_) {
            const uchar* texels = tex_.row(k_, j0 + r) + i0 * CN;
            for (int g = 0; g < kVectors; ++g) {
                const V32 weights = hn::TableLookupLanes(hn::PromoteTo(d, hn::LoadU(d16, w + expansion.first(g))),
                                                         expansion.indices[g]);
                acc[g] = hn::Add(acc[g], hn::Mul(hn::PromoteTo(d, hn::LoadU(d8, texels + g * kStep)), weights));
            }
        }
        int32_t sums[kLanes];
        for (int g = 0; g < kVectors; ++g) hn::StoreU(acc[g], d, sums + g * kStep);
        // Every lane's texel has its weight, 0 past the window (stride_): a
        // sum of a fixed count. The band's partner, OpenCV's pixel, times its
        // units: a constant c gives c (2^14 - b) + c b, c exactly.
        int32_t sum[CN];
        for (int c = 0; c < CN; ++c) sum[c] = (1 << (PhaseGrid::kWeightBits - 1)) + partnerUnits_ * out[c];
        for (int l = 0; l < kLanes - kLanes % CN; ++l) sum[l % CN] += sums[l];
        for (int c = 0; c < CN; ++c) out[c] = (uchar)(sum[c] >> PhaseGrid::kWeightBits);
    }

    //! The tables: at each phase the tent cover of the footprint's quad
    //! (EdgeCoverage's vector weights, the exact filter's) at the window's
    //! texels, normalised (Eq. 2) to the filter's share (normalise),
    //! [phase][row][texel], stride_ texels to a row, 0 past the window.
    void build(const Quad& q) {
        EdgeCoverage<float> edges;
        if (!edges.build(q)) return weights_.clear();
        constexpr int P = PhaseGrid::kPhases;
        static_assert(P % kBlockLanes == 0 && (P / 2) % kBlockLanes == 0, "the phases fill whole blocks, each half");
        float phaseOffsets[P];
        for (int p = 0; p < P; ++p) phaseOffsets[p] = (float)PhaseGrid::phaseCentre(p);
        static const WeightTable kFlat = WeightTable::exponential(0.0f);
        EdgeCoverage<float>::Terms terms(edges);
        const int taps = rows_ * columns_;
        // cover[t P + px] and fixed[t P + px]: tap t at the phases px of one row phase.
        std::vector<float> cover((size_t)taps * P);
        std::vector<int32_t> fixed((size_t)taps * P);
        // A row's vectors read weights past its texels', into the next row's
        // (for lanes past its stride, which the expansion leaves out), past
        // the last row into the slack.
        weights_.assign((size_t)P * P * rows_ * stride_ + kSlack, 0);
        for (int py = 0; py < P; ++py) {
            for (int r = 0; r < rows_; ++r) {
                terms.setRow((float)(first_.y + r) - phaseOffsets[py]);
                for (int i = 0; i < columns_; ++i)
                    for (int px = 0; px < P; px += kBlockLanes) {
                        const BlockV u =
                            hn::Sub(hn::Set(BlockD(), (float)(first_.x + i)), hn::LoadU(BlockD(), phaseOffsets + px));
                        const BlockV au[4] = {hn::Mul(terms.a[0], u), hn::Mul(terms.a[1], u), hn::Mul(terms.a[2], u),
                                              hn::Mul(terms.a[3], u)};
                        hn::StoreU(edges.weights<true>(terms, au, kFlat), BlockD(),
                                   cover.data() + (size_t)(r * columns_ + i) * P + px);
                    }
            }
            normalise(cover.data(), py, fixed.data());
            for (int px = 0; px < P; ++px) {
                int16_t* to = weights_.data() + ((size_t)py * P + px) * rows_ * stride_;
                for (int r = 0; r < rows_; ++r)
                    for (int i = 0; i < columns_; ++i)
                        to[r * stride_ + i] = (int16_t)fixed[(size_t)(r * columns_ + i) * P + px];
            }
        }
    }

    //! The covers of row phase py, cover[t P + px], normalised to sum to the
    //! filter's share (Eq. 2) in fixed point: fixed[t P + px], summing to
    //! exactly 2^kWeightBits less partnerUnits_, the rounding's remainder on
    //! the tap nearest the centre (the largest: the tent cover of a centrally
    //! symmetric quad is unimodal). Every build rounds alike.
    void normalise(const float* cover, int py, int32_t* fixed) const {
        constexpr int P = PhaseGrid::kPhases;
        const BlockD d;
        const hn::RebindToSigned<BlockD> di;
        const int taps = rows_ * columns_;
        const int32_t units = (1 << PhaseGrid::kWeightBits) - partnerUnits_;
        const int nearestRow = (py < P / 2 ? 0 : 1) - first_.y;
        for (int px = 0; px < P; px += kBlockLanes) {
            BlockV total = hn::Zero(d);
            for (int t = 0; t < taps; ++t) total = hn::Add(total, hn::LoadU(d, cover + (size_t)t * P + px));
            const BlockV scale = hn::Div(hn::Set(d, (float)units), total);
            auto sum = hn::Zero(di);
            for (int t = 0; t < taps; ++t) {
                const auto rounded = roundNonNegative(hn::Mul(hn::LoadU(d, cover + (size_t)t * P + px), scale));
                hn::StoreU(rounded, di, fixed + (size_t)t * P + px);
                sum = hn::Add(sum, rounded);
            }
            const size_t nearest = (size_t)(nearestRow * columns_ + (px < P / 2 ? 0 : 1) - first_.x) * P + px;
            hn::StoreU(hn::Add(hn::LoadU(di, fixed + nearest), hn::Sub(hn::Set(di, units), sum)), di,
                       fixed + nearest);
        }
    }

    const Texture<uchar, CN>& tex_;
    int k_;
    int partnerUnits_; //!< OpenCV's pixel's share in the hand-over band, in units of 2^-kWeightBits
    double perX_[2];   //!< the level's (u, v) per destination column, in 1/1024 texel
    double perY_[2];   //!< the level's (u, v) per destination row
    double offset_[2]; //!< the level's (u, v) at destination (0, 0)
    Point first_;      //!< the window's first texel relative to the centre's
    int columns_ = 0, rows_ = 0, chunks_ = 0, lanes_ = 0;
    int stride_ = 0; //!< weights to a row of a phase's table: every texel a lane holds
    std::vector<int16_t> weights_; //!< [phase v][phase u][row][texel], and kSlack more
};

//! The call's phase tables where the default filter may take its pixels
//! from them: 8-bit texels, an affine map, LOD_AREA at alpha 0, footprints of
//! more than a texel (smaller ones are interpolation's) and, in the hand-over
//! band, OpenCV's pixels in the destination to blend into (an affine map's
//! WarpPlan region is all of it or none: every footprint is alike); else
//! null. The level is the exact filter's for the footprint (lodArea, `maxSide`).
template <typename T, int CN>
std::unique_ptr<const PhaseTableRows<CN>> phaseTablesFor(const Texture<T, CN>& tex, const FilterSetup& setup,
                                                         float maxSide) {
    if constexpr (!std::is_same<T, uchar>::value) {
        return nullptr;
    } else {
        if (!setup.phaseTables || !setup.affine || setup.params.lod != LOD_AREA || !setup.distanceWeights.flat())
            return nullptr;
        const Quad q = affineFootprint<float>(*setup.affine);
        const float area = quadArea(q);
        if (!(area > 1.0f)) return nullptr;
        const bool band = area < kHandoverEnd * kHandoverEnd;
        if (band && setup.interpolated.empty()) return nullptr;
        const double share = band ? handoverShare(area) : 1.0;
        const int k = levelOf(lodArea(area, boundingBox(q), setup.params.texels, maxSide), tex.top());
        auto tables = std::make_unique<const PhaseTableRows<CN>>(tex, *setup.affine, k, share);
        return tables->valid() ? std::move(tables) : nullptr;
    }
}

MIPWARP_SIMD_END

#endif
