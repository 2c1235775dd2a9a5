// The pyramid's 2x2 box (mipmap.cpp), a row of parents at a time: each parent
// the plain mean of its four children, which is what a texel of level k + 1
// is wherever its children cover equal areas (Williams 1983; the odd edges
// stay in mipmap.cpp). Integer texels round as cv::resize's exact 2x
// INTER_AREA rounds them, (a + b + c + d + 2) >> 2; float texels are summed in
// pairs, ((a + b) + (c + d)) / 4, so that four equal children give exactly
// their value. A float parent whose mean is NaN is taken again over its
// children that are not NaN (meanOfValid, valid_mean.hpp), so that it is NaN
// only where all four are: the test is an add per vector of parents (a
// compare per parent one at a time), and the second mean is paid only where
// a child is NaN. Every build computes each
// parent by the same operations, so every build gives the same pyramid: the
// vector loops (8-bit and float texels, 1 to 4 channels; Highway's
// interleaved loads split the channels) only do many parents at once, and
// reduceParents, one element at a time, is the rest and the reference
// (tests/test_mipmap.cpp).
#include "precomp.hpp"
#include "simd_build.hpp"
#include "valid_mean.hpp"
#include "work_type.hpp"

#if defined(MIPWARP_PYRAMID_REDUCE_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_PYRAMID_REDUCE_INL_H
#undef MIPWARP_PYRAMID_REDUCE_INL_H
#else
#define MIPWARP_PYRAMID_REDUCE_INL_H
#endif

MIPWARP_SIMD_BEGIN

namespace reduce {

namespace hn = ::hwy::HWY_NAMESPACE;

//! The mean of four children that cover equal areas.
template <typename T>
inline T mean4(T a, T b, T c, T d) {
    if constexpr (std::is_integral<T>::value) return (T)((a + b + c + d + 2) >> 2);
    else return ((a + b) + (c + d)) * T(0.25);
}

//! Float parents from .. n - 1 whose mean is NaN, again over their children
//! that are not NaN.
template <typename T>
void leaveNaNChildrenOut(const T* top, const T* bottom, T* out, int cn, int from, int n) {
    for (int i = from * cn; i < n * cn; ++i) {
        if (!std::isnan(out[i])) continue;
        const int j = 2 * i - i % cn;
        const double t[] = {double(top[j]), double(top[j + cn]), double(bottom[j]),
                            double(bottom[j + cn])},
                     w[] = {1, 1, 1, 1};
        out[i] = (T)meanOfValid(t, w, 4);
    }
}

//! Parents from .. n - 1 of rows `top` and `bottom`, `cn` channels, one
//! element at a time; for floats, a NaN among them noted without a branch
//! and, where there is one, left out afterwards.
template <typename T>
void reduceParents(const T* top, const T* bottom, T* out, int cn, int from, int n) {
    bool nan = false;
    for (int i = from * cn; i < n * cn; ++i) {
        const int j = 2 * i - i % cn; // the first child's element of parent element i
        out[i] = mean4<T>(top[j], top[j + cn], bottom[j], bottom[j + cn]);
        if constexpr (std::is_floating_point<T>::value) nan |= std::isnan(out[i]);
    }
    if constexpr (std::is_floating_point<T>::value)
        if (nan) leaveNaNChildrenOut(top, bottom, out, cn, from, n);
}

#if HWY_TARGET != HWY_SCALAR
//! Lanes(d) pixels of CN channels at p, channel c in v[c].
template <int CN, class D>
void loadPixels(D d, const hn::TFromD<D>* p, hn::Vec<D>* v) {
    if constexpr (CN == 1) v[0] = hn::LoadU(d, p);
    else if constexpr (CN == 2) hn::LoadInterleaved2(d, p, v[0], v[1]);
    else if constexpr (CN == 3) hn::LoadInterleaved3(d, p, v[0], v[1], v[2]);
    else hn::LoadInterleaved4(d, p, v[0], v[1], v[2], v[3]);
}

template <int CN, class D>
void storePixels(D d, const hn::Vec<D>* v, hn::TFromD<D>* p) {
    if constexpr (CN == 1) hn::StoreU(v[0], d, p);
    else if constexpr (CN == 2) hn::StoreInterleaved2(v[0], v[1], d, p);
    else if constexpr (CN == 3) hn::StoreInterleaved3(v[0], v[1], v[2], d, p);
    else hn::StoreInterleaved4(v[0], v[1], v[2], v[3], d, p);
}

//! 8-bit parents, half a vector of them per step: the children of each
//! channel in bytes, whose pairs are the 16-bit lanes of the same vector, so
//! that each lane's low and high byte sum to the pair. At most 256 bits: on
//! AVX3 the 512-bit deinterleaving loads took 1.7x the time of 256-bit ones
//! for a 4096^2 8UC3 source (from memory), and the same at 1024^2 (Zen 4).
//! Returns the parents done.
template <int CN>
int reduce8(const uint8_t* top, const uint8_t* bottom, uint8_t* out, int n) {
    const hn::CappedTag<uint8_t, 32> d8;
    const hn::Repartition<uint16_t, decltype(d8)> d16;
    const hn::Rebind<int16_t, decltype(d16)> di16;
    const hn::Rebind<uint8_t, decltype(d16)> dParents;
    const int step = (int)hn::Lanes(d16);
    const auto pairs = [&](hn::Vec<decltype(d8)> v) {
        const auto w = hn::BitCast(d16, v);
        return hn::Add(hn::And(w, hn::Set(d16, 0xff)), hn::ShiftRight<8>(w));
    };
    int x = 0;
    for (; x + step <= n; x += step) {
        hn::Vec<decltype(d8)> a[CN], b[CN];
        loadPixels<CN>(d8, top + 2 * x * CN, a);
        loadPixels<CN>(d8, bottom + 2 * x * CN, b);
        hn::Vec<decltype(dParents)> parents[CN];
        for (int c = 0; c < CN; ++c) {
            const auto sum = hn::Add(hn::Add(pairs(a[c]), pairs(b[c])), hn::Set(d16, 2));
            parents[c] = hn::DemoteTo(dParents, hn::BitCast(di16, hn::ShiftRight<2>(sum)));
        }
        storePixels<CN>(dParents, parents, out + x * CN);
    }
    return x;
}

//! Float parents, a vector of them per step: the even and the odd children
//! of each channel gathered from two vectors of children; a row whose
//! parents hold a NaN handed to leaveNaNChildrenOut once, at its end (one
//! add per vector of parents in the loop, no branch).
template <int CN>
int reduceFloat(const float* top, const float* bottom, float* out, int n) {
    const hn::ScalableTag<float> d;
    const int step = (int)hn::Lanes(d);
    const auto pairs = [&](const float* row, hn::Vec<decltype(d)>* sums) {
        hn::Vec<decltype(d)> lo[CN], hi[CN];
        loadPixels<CN>(d, row, lo);
        loadPixels<CN>(d, row + step * CN, hi);
        for (int c = 0; c < CN; ++c) sums[c] = hn::Add(hn::ConcatEven(d, hi[c], lo[c]), hn::ConcatOdd(d, hi[c], lo[c]));
    };
    // The sum of the row's parents, per channel: NaN if one of them is (or
    // if it holds infinities of both signs, which the scan finds no NaN in).
    hn::Vec<decltype(d)> sums[CN];
    for (int c = 0; c < CN; ++c) sums[c] = hn::Zero(d);
    int x = 0;
    for (; x + step <= n; x += step) {
        hn::Vec<decltype(d)> a[CN], b[CN];
        pairs(top + 2 * x * CN, a);
        pairs(bottom + 2 * x * CN, b);
        for (int c = 0; c < CN; ++c) {
            a[c] = hn::Mul(hn::Add(a[c], b[c]), hn::Set(d, 0.25f));
            sums[c] = hn::Add(sums[c], a[c]);
        }
        storePixels<CN>(d, a, out + x * CN);
    }
    auto nan = hn::IsNaN(sums[0]);
    for (int c = 1; c < CN; ++c) nan = hn::Or(nan, hn::IsNaN(sums[c]));
    if (HWY_UNLIKELY(!hn::AllFalse(d, nan))) leaveNaNChildrenOut<float>(top, bottom, out, CN, 0, x);
    return x;
}

//! The parents a vector loop does of a row of `type`, from 0 on.
inline int reduceByVectors(int type, const uchar* top, const uchar* bottom, uchar* out, int n) {
    const auto f = [](const uchar* p) { return (const float*)p; };
    switch (type) {
    case CV_8UC1: return reduce8<1>(top, bottom, out, n);
    case CV_8UC2: return reduce8<2>(top, bottom, out, n);
    case CV_8UC3: return reduce8<3>(top, bottom, out, n);
    case CV_8UC4: return reduce8<4>(top, bottom, out, n);
    case CV_32FC1: return reduceFloat<1>(f(top), f(bottom), (float*)out, n);
    case CV_32FC2: return reduceFloat<2>(f(top), f(bottom), (float*)out, n);
    case CV_32FC3: return reduceFloat<3>(f(top), f(bottom), (float*)out, n);
    case CV_32FC4: return reduceFloat<4>(f(top), f(bottom), (float*)out, n);
    default: return 0;
    }
}
#endif

} // namespace reduce

MIPWARP_SIMD_END

#endif
