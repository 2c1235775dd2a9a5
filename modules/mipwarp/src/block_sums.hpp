// Sums of texels read straight from a level's rows in vector registers: the
// interior taps of a reconstruction (InteriorSum, OpenCV's 128-bit
// intrinsics) and the Gaussian's blocks of texels in groups as wide as the
// build's vectors (BlockSum, Highway), each doing the scalar sum's
// arithmetic per channel.
#include "level_access.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <cstring>

#if defined(MIPWARP_BLOCK_SUMS_HPP) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_BLOCK_SUMS_HPP
#undef MIPWARP_BLOCK_SUMS_HPP
#else
#define MIPWARP_BLOCK_SUMS_HPP
#endif

MIPWARP_SIMD_BEGIN

//! Four 8-bit texels, or one 8-bit texel of 3 or 4 channels, as floats.
//! Through an aligned word: v_load_expand_q reads its 4 bytes as an int, which
//! a texel of 3 bytes may not be aligned for (undefined behaviour that UBSan
//! reports). A texel of 3 channels reads into the next one (kReadMargin).
inline v_float32x4 loadFourBytes(const uchar* p) {
    alignas(int) uchar word[4];
    std::memcpy(word, p, 4);
    return v_cvt_f32(v_reinterpret_as_s32(v_load_expand_q(word)));
}

//! A weighted sum of texels inside the image (Texture::readable), in texel
//! order and channel by channel, so that any channel count does the same
//! arithmetic per channel; relative to the accumulator's reference.
template <typename T, int CN, bool kWide = std::is_same<T, uchar>::value && (CN == 3 || CN == 4)>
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

//! 8-bit texels of 3 or 4 channels, all channels of a texel in one vector:
//! lane c does the scalar sum's arithmetic for channel c in the same order
//! (mul then add, no fused multiply-add), so the sum is the same to the bit.
template <int CN>
struct InteriorSum<uchar, CN, true> {
    v_float32x4 sum = v_setzero_f32();
    float weight = 0;

    static_assert(!kRelativeSums<uchar>, "8-bit sums are plain");
    explicit InteriorSum(const Accumulator<uchar, CN>&) {}
    void add(const uchar* texel, float w) {
        sum = sum + v_setall_f32(w) * loadFourBytes(texel);
        weight += w;
    }
    void addTo(Accumulator<uchar, CN>& acc) const {
        float lanes[4];
        v_store(lanes, sum);
        for (int c = 0; c < CN; ++c) acc.sum[c] += lanes[c];
        acc.weight += weight;
    }
};

namespace hn = ::hwy::HWY_NAMESPACE;

//! The block kernels' vectors of floats, as wide as the build's registers: 4
//! lanes on SSE4, 8 on AVX2, 16 on AVX3, 1 on SCALAR.
using BlockD = hn::ScalableTag<float>;
using BlockV = hn::Vec<BlockD>;
constexpr int kBlockLanes = (int)hn::MaxLanes(BlockD());

//! A group of the block kernel: kGroupCols neighbours along a row on each of
//! kGroupRows rows, lane l at column l % kGroupCols of row l / kGroupCols.
//! Footprints at their level are mostly 5-8 texels wide (M = 32), so a
//! vector wider than 8 lanes takes two rows rather than idle lanes.
constexpr int kGroupCols = kBlockLanes < 8 ? kBlockLanes : 8;
constexpr int kGroupRows = kBlockLanes / kGroupCols;
static_assert(kGroupRows <= 2, "a group spans one or two rows");

//! The lanes of v added up in lane order, the order every BlockSum keeps.
inline float sumOfLanes(BlockV v) {
    float l[kBlockLanes];
    hn::StoreU(v, BlockD(), l);
    float sum = l[0];
    for (int t = 1; t < kBlockLanes; ++t) sum += l[t];
    return sum;
}

//! Vector v of a group's values of type V, CN to a texel, in group order:
//! the group's rows, CN kGroupCols values each, read as one sequence.
template <typename V, int CN>
HWY_INLINE hn::Vec<hn::Rebind<V, BlockD>> loadGroup(const V* const* rows, int v) {
    const hn::Rebind<V, BlockD> d;
    if constexpr (kGroupRows == 1) {
        return hn::LoadU(d, rows[0] + v * kBlockLanes);
    } else {
        // Each half of the vector lies on one row: kGroupCols values, CN of
        // them to a row. (Combine unqualified, found at instantiation: the
        // one-lane build has none.)
        const hn::Half<decltype(d)> dh;
        const int lo = 2 * v, hi = 2 * v + 1;
        return Combine(d, hn::LoadU(dh, rows[hi / CN] + (hi % CN) * kGroupCols),
                           hn::LoadU(dh, rows[lo / CN] + (lo % CN) * kGroupCols));
    }
}

//! The weighted sum of a block of texels inside the image, taken in groups
//! (kGroupCols x kGroupRows) with one partial sum per place in the group:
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
    //! The group's texels, from the group's first column on each of its rows, with weights w.
    void add(const T* const* rows, BlockV w) {
        weight = hn::Add(weight, w);
        float ws[kBlockLanes];
        hn::StoreU(w, BlockD(), ws);
        for (int t = 0; t < kBlockLanes; ++t)
            if (ws[t] != 0) {
                const T* texel = rows[t / kGroupCols] + (t % kGroupCols) * CN;
                for (int c = 0; c < CN; ++c) part[t][c] += (WT)ws[t] * ((WT)texel[c] - ref[c]);
            }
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
    void add(const float* const* rows, BlockV w) {
        const BlockD d;
        weight = hn::Add(weight, w);
        const BlockV term = hn::Mul(w, hn::Sub(loadGroup<float, 1>(rows, 0), ref));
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
    void add(const uchar* const* rows, BlockV w) {
        const BlockD d;
        const hn::Rebind<int32_t, BlockD> di;
        weight = hn::Add(weight, w);
        for (int v = 0; v < CN; ++v) {
            const BlockV spreadW = CN == 1 ? w : hn::TableLookupLanes(w, spread[v]);
            const BlockV texels = hn::ConvertTo(d, hn::PromoteTo(di, loadGroup<uchar, CN>(rows, v)));
            part[v] = hn::MulAdd(spreadW, texels, part[v]); // fused where the build has FMA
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
