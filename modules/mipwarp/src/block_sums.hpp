// Sums of texels read straight from a level's rows in vector registers: the
// interior taps of a reconstruction (InteriorSum) and the Gaussian's blocks
// of four texels (BlockSum), each doing the scalar sum's arithmetic per channel.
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

//! The lanes of v added up in lane order, the order every BlockSum keeps.
inline float sumOfFourLanes(v_float32x4 v) {
    float l[4];
    v_store(l, v);
    return ((l[0] + l[1]) + l[2]) + l[3];
}

//! The weighted sum of a block of texels inside the image, taken as groups of
//! four neighbours along a row with one partial sum per place in the group:
//! four independent chains of additions instead of one, added up in a fixed
//! order at the end, the same arithmetic per channel for any channel count.
//! The generic form skips texels of weight 0, since 0 * NaN is NaN. Terms
//! are relative to the accumulator's reference (kRelativeSums).
template <typename T, int CN>
struct BlockSum {
    using WT = WorkType<T>;
    const WT* ref;
    WT part[4][CN] = {};
    v_float32x4 weight = v_setzero_f32();

    explicit BlockSum(const Accumulator<T, CN>& acc) : ref(acc.ref) {}
    //! The four texels at `texels` with weights w.
    void add(const T* texels, v_float32x4 w) {
        weight = weight + w;
        float ws[4];
        v_store(ws, w);
        for (int t = 0; t < 4; ++t)
            if (ws[t] != 0)
                for (int c = 0; c < CN; ++c) part[t][c] += (WT)ws[t] * ((WT)texels[t * CN + c] - ref[c]);
    }
    void addTo(Accumulator<T, CN>& acc) const {
        for (int c = 0; c < CN; ++c) acc.sum[c] += ((part[0][c] + part[1][c]) + part[2][c]) + part[3][c];
        acc.weight += sumOfFourLanes(weight);
    }
};

//! One channel of 8-bit or float texels: the group's four texels are one
//! vector, lane t the partial sum of place t. A float texel of weight 0 adds
//! exactly 0, as in the generic form, whatever its value (an 8-bit one is
//! never NaN, so it needs no select); float terms are relative to the
//! reference, 8-bit ones plain (kRelativeSums).
template <typename T>
struct OneChannelBlockSum {
    v_float32x4 ref, part = v_setzero_f32(), weight = v_setzero_f32();

    explicit OneChannelBlockSum(const Accumulator<T, 1>& acc) : ref(v_setall_f32(acc.ref[0])) {}
    void add(const T* texels, v_float32x4 w) {
        weight = weight + w;
        if constexpr (std::is_same<T, float>::value)
            part = part + v_select(w != v_setzero_f32(), w * (v_load(texels) - ref), v_setzero_f32());
        else
            part = part + w * loadFourBytes(texels);
    }
    void addTo(Accumulator<T, 1>& acc) const {
        acc.sum[0] += sumOfFourLanes(part);
        acc.weight += sumOfFourLanes(weight);
    }
};
template <>
struct BlockSum<uchar, 1> : OneChannelBlockSum<uchar> {
    using OneChannelBlockSum::OneChannelBlockSum;
};
template <>
struct BlockSum<float, 1> : OneChannelBlockSum<float> {
    using OneChannelBlockSum::OneChannelBlockSum;
};

//! 8-bit texels of 3 or 4 channels: a texel's channels in one vector, lane c
//! doing the generic form's arithmetic for channel c.
template <int CN>
struct WideBlockSum {
    v_float32x4 part[4] = {v_setzero_f32(), v_setzero_f32(), v_setzero_f32(), v_setzero_f32()};
    v_float32x4 weight = v_setzero_f32();

    explicit WideBlockSum(const Accumulator<uchar, CN>&) {}

    void add(const uchar* texels, v_float32x4 w) {
        weight = weight + w;
        part[0] = part[0] + v_broadcast_element<0>(w) * loadFourBytes(texels);
        part[1] = part[1] + v_broadcast_element<1>(w) * loadFourBytes(texels + CN);
        part[2] = part[2] + v_broadcast_element<2>(w) * loadFourBytes(texels + 2 * CN);
        part[3] = part[3] + v_broadcast_element<3>(w) * loadFourBytes(texels + 3 * CN);
    }
    void addTo(Accumulator<uchar, CN>& acc) const {
        float lanes[4];
        v_store(lanes, ((part[0] + part[1]) + part[2]) + part[3]);
        for (int c = 0; c < CN; ++c) acc.sum[c] += lanes[c];
        acc.weight += sumOfFourLanes(weight);
    }
};
template <>
struct BlockSum<uchar, 4> : WideBlockSum<4> {
    using WideBlockSum::WideBlockSum;
};

#if CV_SSE2
//! 8-bit texels of 3 channels: the group's 12 bytes as three vectors, lane l
//! of vector v holding byte 4 v + l, that is place (4 v + l) / 3 and channel
//! (4 v + l) % 3, times the weights spread to match; the places are summed
//! apart as in the generic form. Its 16-byte load reaches past the group (GaussianFilter::blockEnd).
template <>
struct BlockSum<uchar, 3> {
    v_float32x4 part[3] = {v_setzero_f32(), v_setzero_f32(), v_setzero_f32()};
    v_float32x4 weight = v_setzero_f32();

    explicit BlockSum(const Accumulator<uchar, 3>&) {}

    void add(const uchar* texels, v_float32x4 w) {
        weight = weight + w;
        v_uint16x8 lo, hi;
        v_expand(v_load(texels), lo, hi);
        v_uint32x4 b0, b1, b2, b3;
        v_expand(lo, b0, b1);
        v_expand(hi, b2, b3);
        const __m128 x = w.val;
        part[0] = part[0] + v_cvt_f32(v_reinterpret_as_s32(b0)) * v_float32x4(_mm_shuffle_ps(x, x, _MM_SHUFFLE(1, 0, 0, 0)));
        part[1] = part[1] + v_cvt_f32(v_reinterpret_as_s32(b1)) * v_float32x4(_mm_shuffle_ps(x, x, _MM_SHUFFLE(2, 2, 1, 1)));
        part[2] = part[2] + v_cvt_f32(v_reinterpret_as_s32(b2)) * v_float32x4(_mm_shuffle_ps(x, x, _MM_SHUFFLE(3, 3, 3, 2)));
    }
    void addTo(Accumulator<uchar, 3>& acc) const {
        float f[12];
        for (int v = 0; v < 3; ++v) v_store(f + 4 * v, part[v]);
        for (int c = 0; c < 3; ++c) acc.sum[c] += ((f[c] + f[3 + c]) + f[6 + c]) + f[9 + c];
        acc.weight += sumOfFourLanes(weight);
    }
};
#endif

MIPWARP_SIMD_END

#endif
