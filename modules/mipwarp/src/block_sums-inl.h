// Sums of texels read straight from a level's rows in vector registers
// (Highway's ops): the interior taps of a reconstruction (InteriorSum, a
// texel's channels in four lanes) and the Gaussian's blocks of texels in
// groups as wide as the build's vectors (BlockSum), each doing the scalar
// sum's arithmetic per channel.
#include "level_access-inl.h"

#if defined(MIPWARP_BLOCK_SUMS_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_BLOCK_SUMS_INL_H
#undef MIPWARP_BLOCK_SUMS_INL_H
#else
#define MIPWARP_BLOCK_SUMS_INL_H
#endif

MIPWARP_SIMD_BEGIN

namespace hn = ::hwy::HWY_NAMESPACE;

//! Four floats in one vector: a texel's channels (InteriorSum) or a quad's
//! four edges (EdgeCoverage::build), each lane a chain of its own, so that
//! wider vectors would hold nothing more. Every build but SCALAR has them;
//! SCALAR's vectors have one lane, and there the code takes its scalar form,
//! the same arithmetic lane by lane.
using FourD = hn::CappedTag<float, 4>;
using FourV = hn::Vec<FourD>;

//! Lanes(d) 8-bit values at p, as floats. Highway loads fewer than 16 bytes
//! through a copy, which needs no alignment (a 3-channel texel has none).
template <class D>
HWY_INLINE hn::Vec<D> loadBytes(D d, const uchar* p) {
    const hn::Rebind<int32_t, D> di;
    return hn::ConvertTo(d, hn::PromoteTo(di, hn::LoadU(hn::Rebind<uint8_t, D>(), p)));
}

//! Round half to even of 0 <= x < 2^23 in every lane, as cvtps2dq: x + 2^23
//! has no fraction bits left, and its mantissa is the integer. (Highway's
//! NearestInt adds an overflow fix-up on x86 and, on SCALAR, rounds x + 1/2,
//! which can round up once more.) Every build rounds alike.
template <class V>
HWY_INLINE auto roundNonNegative(V x) {
    const hn::DFromV<V> d;
    const hn::RebindToSigned<decltype(d)> di;
    const V big = hn::Set(d, 8388608.f);
    return hn::Sub(hn::BitCast(di, hn::Add(x, big)), hn::BitCast(di, big));
}

//! A weighted sum of texels inside the image (Texture::readable), in texel
//! order and channel by channel, so that any channel count does the same
//! arithmetic per channel; relative to the accumulator's reference.
template <typename T, int CN,
          bool kWide = HWY_TARGET != HWY_SCALAR && std::is_same<T, uchar>::value && (CN == 3 || CN == 4)>
struct InteriorSum {
    using WT = WorkType<T>;
    const WT* ref;
    WT sum[CN] = {};
    WT weight = 0;

    explicit InteriorSum(const Accumulator<T, CN>& acc) : ref(acc.ref) {}
    void add(const T* texel, WT w) {
        for (int c = 0; c < CN; ++c) sum[c] += w * ((WT)texel[c] - ref[c]);
        weight += w;
    }
    void addTo(Accumulator<T, CN>& acc) const {
        for (int c = 0; c < CN; ++c) acc.sum[c] += sum[c];
        acc.weight += weight;
    }
};

//! 8-bit texels of 3 or 4 channels, all channels of a texel in one vector of
//! four (FourD): lane c does the scalar sum's arithmetic for channel c in the
//! same order (mul then add, no fused multiply-add), so the sum is the same
//! to the bit. Four lanes on every build: each channel is one chain of
//! additions in tap order, which more lanes could only reorder. A texel of 3
//! channels reads into the next one (kReadMargin).
template <int CN>
struct InteriorSum<uchar, CN, true> {
    FourV sum = hn::Zero(FourD());
    float weight = 0;

    static_assert(!kRelativeSums<uchar>, "8-bit sums are plain");
    explicit InteriorSum(const Accumulator<uchar, CN>&) {}
    void add(const uchar* texel, float w) {
        const FourD d;
        sum = hn::Add(sum, hn::Mul(hn::Set(d, w), loadBytes(d, texel)));
        weight += w;
    }
    void addTo(Accumulator<uchar, CN>& acc) const {
        float lanes[4];
        hn::StoreU(sum, FourD(), lanes);
        for (int c = 0; c < CN; ++c) acc.sum[c] += lanes[c];
        acc.weight += weight;
    }
};

//! The block kernels' vectors of floats, as wide as the build's registers up
//! to 8 lanes: 4 on SSE4, 8 on AVX2 and AVX3, 1 on SCALAR. A group is that
//! many neighbours along a row: footprints at their level are mostly 5-8
//! texels wide (M = 32), and 16 lanes as two rows of 8 took 20% longer than 8
//! on AVX3 (Zen 4 splits 512-bit operations in two; docs/performance_kernels.md).
using BlockD = hn::CappedTag<float, 8>;
using BlockV = hn::Vec<BlockD>;
constexpr int kBlockLanes = (int)hn::MaxLanes(BlockD());

//! The lanes of v added up in lane order, the order every BlockSum keeps.
inline float sumOfLanes(BlockV v) {
    float l[kBlockLanes];
    hn::StoreU(v, BlockD(), l);
    float sum = l[0];
    for (int t = 1; t < kBlockLanes; ++t) sum += l[t];
    return sum;
}

//! The weighted sum of a block of texels inside the image, taken in groups of
//! kBlockLanes neighbours along a row with one partial sum per place in the group:
//! independent chains of additions instead of one, added up in place order
//! at the end, the same arithmetic per channel for any channel count. The
//! generic form skips texels of weight 0, since 0 * NaN is NaN. Terms are
//! relative to the accumulator's reference (kRelativeSums).
template <typename T, int CN>
struct BlockSum {
    using WT = WorkType<T>;
    const WT* ref;
    WT part[kBlockLanes][CN] = {};
    BlockV weight = hn::Zero(BlockD());

    explicit BlockSum(const Accumulator<T, CN>& acc) : ref(acc.ref) {}
    //! The group's texels at `texels` with weights w.
    void add(const T* texels, BlockV w) {
        weight = hn::Add(weight, w);
        float ws[kBlockLanes];
        hn::StoreU(w, BlockD(), ws);
        for (int t = 0; t < kBlockLanes; ++t)
            if (ws[t] != 0)
                for (int c = 0; c < CN; ++c) part[t][c] += (WT)ws[t] * ((WT)texels[t * CN + c] - ref[c]);
    }
    void addTo(Accumulator<T, CN>& acc) const {
        for (int c = 0; c < CN; ++c) {
            WT sum = part[0][c];
            for (int t = 1; t < kBlockLanes; ++t) sum += part[t][c];
            acc.sum[c] += sum;
        }
        acc.weight += sumOfLanes(weight);
    }
};

//! One channel of float texels: the group's texels are one vector, lane t
//! the partial sum of place t. A texel of weight 0 adds exactly 0, as in the
//! generic form, whatever its value.
template <>
struct BlockSum<float, 1> {
    BlockV ref, part = hn::Zero(BlockD()), weight = hn::Zero(BlockD());

    explicit BlockSum(const Accumulator<float, 1>& acc) : ref(hn::Set(BlockD(), acc.ref[0])) {}
    void add(const float* texels, BlockV w) {
        const BlockD d;
        weight = hn::Add(weight, w);
        const BlockV term = hn::Mul(w, hn::Sub(hn::LoadU(d, texels), ref));
        part = hn::Add(part, hn::IfThenElseZero(hn::Ne(w, hn::Zero(d)), term));
    }
    void addTo(Accumulator<float, 1>& acc) const {
        acc.sum[0] += sumOfLanes(part);
        acc.weight += sumOfLanes(weight);
    }
};

//! 8-bit texels of 1 to 4 channels (plain sums, kRelativeSums; never NaN, so
//! no select): the group's CN kBlockLanes bytes as CN vectors, lane l of
//! vector v holding byte b = v kBlockLanes + l, that is place b / CN and
//! channel b % CN, times the weights spread to match; each byte's product
//! is the generic form's, and the places are summed in order at the end.
template <int CN>
struct BlockSum<uchar, CN> {
    using Spread = decltype(hn::SetTableIndices(BlockD(), (const int32_t*)nullptr));
    BlockV part[CN];
    BlockV weight = hn::Zero(BlockD());
    Spread spread[CN]; //!< lane l of vector v takes the weight of place (v kBlockLanes + l) / CN

    static_assert(!kRelativeSums<uchar>, "8-bit sums are plain");
    explicit BlockSum(const Accumulator<uchar, CN>&) {
        for (int v = 0; v < CN; ++v) {
            int32_t place[kBlockLanes];
            for (int l = 0; l < kBlockLanes; ++l) place[l] = (v * kBlockLanes + l) / CN;
            spread[v] = hn::SetTableIndices(BlockD(), place);
            part[v] = hn::Zero(BlockD());
        }
    }
    void add(const uchar* texels, BlockV w) {
        weight = hn::Add(weight, w);
        for (int v = 0; v < CN; ++v) {
            const BlockV spreadW = CN == 1 ? w : hn::TableLookupLanes(w, spread[v]);
            // Fused where the build has FMA (docs/performance_kernels.md).
            part[v] = hn::MulAdd(spreadW, loadBytes(BlockD(), texels + v * kBlockLanes), part[v]);
        }
    }
    void addTo(Accumulator<uchar, CN>& acc) const {
        float f[CN * kBlockLanes];
        for (int v = 0; v < CN; ++v) hn::StoreU(part[v], BlockD(), f + v * kBlockLanes);
        for (int c = 0; c < CN; ++c) {
            float sum = f[c];
            for (int t = 1; t < kBlockLanes; ++t) sum += f[CN * t + c];
            acc.sum[c] += sum;
        }
        acc.weight += sumOfLanes(weight);
    }
};

MIPWARP_SIMD_END

#endif
