// Eq. 2: the normalised weighted sum of texels, taken relative to a
// reference texel so that a constant stays exact in any precision.
#include "simd_build.hpp"
#include "work_type.hpp"

#if defined(MIPWARP_WEIGHTED_SUM_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_WEIGHTED_SUM_INL_H
#undef MIPWARP_WEIGHTED_SUM_INL_H
#else
#define MIPWARP_WEIGHTED_SUM_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! Whether sums of T texels are taken relative to a reference texel, as
//! t_ref + sum w (t - t_ref) / sum w, which is exactly t_ref for a constant in
//! any precision. 8-bit sums need none: float's error of the plain sum over
//! the texel budget, a few hundred ulps of 255, is far below the half level
//! that rounding to 8 bits absorbs, and their vector kernels stay as they are.
template <typename T>
constexpr bool kRelativeSums = !std::is_same<T, uchar>::value;

//! A weighted sum of texels, relative to `ref` (see kRelativeSums; 0 for
//! 8-bit texels). Texels of the constant border only add weight; the border
//! value joins in at the end, so the scan needs no branch on it.
template <typename T, int CN>
struct Accumulator {
    using WT = WorkType<T>;
    WT ref[CN] = {};     //!< the reference texel, which every term subtracts
    WT sum[CN] = {};     //!< sum of w (t - ref) over texels inside the image
    WT weight = 0;       //!< weight of texels inside the image
    WT borderWeight = 0; //!< weight of BORDER_CONSTANT texels

    //! Takes the terms relative to `texel`, or to `border` (the border value)
    //! where it is null; to 0 where that is not finite, so that a NaN or Inf
    //! reaches only the sums that weigh it. A no-op for 8-bit sums.
    void relativeTo(const T* texel, const WT* border) {
        if constexpr (kRelativeSums<T>)
            for (int c = 0; c < CN; ++c) {
                const WT v = texel ? (WT)texel[c] : border[c];
                ref[c] = std::isfinite(v) ? v : WT(0);
            }
    }
    void add(const T* texel, WT w) {
        if (texel) addInside(texel, w);
        else borderWeight += w;
    }
    //! add() for a texel known to lie inside the image.
    void addInside(const T* texel, WT w) {
        for (int c = 0; c < CN; ++c) sum[c] += w * ((WT)texel[c] - ref[c]);
        weight += w;
    }
    WT total() const { return weight + borderWeight; }
    //! The normalised sum (Eq. 2); the caller checks total() > 0. Border
    //! texels count with their weight, negative ones (the lobes of cubic and
    //! Lanczos kernels) included, as cv::remap counts them. A border value
    //! that is not a number (a float image's NaN for "no data") reaches only
    //! the pixels that read the border: 0 * NaN would be NaN.
    void result(const WT* borderValue, WT* out) const {
        const WT norm = WT(1) / total();
        for (int c = 0; c < CN; ++c)
            out[c] = ref[c] + (borderWeight != 0 ? sum[c] + borderWeight * (borderValue[c] - ref[c]) : sum[c]) * norm;
    }
};

MIPWARP_SIMD_END

#endif
