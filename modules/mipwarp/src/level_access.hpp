// Read access to the pyramid: texels with border extrapolation at any level,
// row scans for the footprint filters, and point reconstruction (nearest,
// bilinear, bicubic, Lanczos) for magnification and for the trilinear filter.
#ifndef MIPWARP_TEXTURE_HPP
#define MIPWARP_TEXTURE_HPP

#include "border.hpp"
#include "precomp.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <cstring>
#include <limits>
#include <vector>

namespace cv {
namespace mipwarp {

//! Accumulation type, which is also the geometry's (coordinates and weights):
//! float, or double for CV_64F sources.
template <typename T>
using WorkType = typename std::conditional<std::is_same<T, double>::value, double, float>::type;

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

//! Four 8-bit texels, or one 8-bit texel of 3 or 4 channels, as floats.
//! Through an aligned word: v_load_expand_q reads its 4 bytes as an int, which
//! a texel of 3 bytes may not be aligned for (undefined behaviour that UBSan
//! reports). A texel of 3 channels reads a byte of the next one.
inline v_float32x4 loadFourBytes(const uchar* p) {
    alignas(int) uchar word[4];
    std::memcpy(word, p, 4);
    return v_cvt_f32(v_reinterpret_as_s32(v_load_expand_q(word)));
}

//! A weighted sum of texels inside the image (Texture::interior), in texel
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
//! apart as in the generic form. Reads 4 bytes past the group.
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

template <typename T, int CN>
class Texture {
public:
    using WT = WorkType<T>;
    using R = WT; //!< the precision of coordinates and weights

    //! The border value saturated to T, as cv2 converts it.
    Texture(const Mipmap& pyramid, int borderMode, const Scalar& borderValue) : mode_(borderMode) {
        for (int k = 0; k < pyramid.levels(); ++k) levels_.push_back(pyramid.level(k));
        for (int c = 0; c < CN; ++c) border_[c] = (WT)saturate_cast<T>(borderValue[c]);
        const T* topTexel = levels_.back().template ptr<T>(0);
        for (int c = 0; c < CN; ++c) mean_[c] = (WT)topTexel[c];
    }

    int top() const { return (int)levels_.size() - 1; }
    //! Level k of the pyramid, for the kernels that read its rows themselves.
    const Mat& level(int k) const { return levels_[k]; }

    //! True when texels [i0, i1] x [j0, j1] of level k lie inside it with a
    //! texel to the right of i1, which loadFourBytes reads a byte of: the
    //! block can be read straight from the rows, without border extrapolation.
    bool interior(int k, int i0, int i1, int j0, int j1) const {
        const Mat& m = levels_[k];
        return i0 >= 0 && j0 >= 0 && i1 + 1 < m.cols && j1 < m.rows;
    }
    const WT* borderValue() const { return border_; }
    //! The mean of the whole image: the top level's single texel.
    const WT* mean() const { return mean_; }

    //! Texel (i, j) of level k after border extrapolation; nullptr for the constant border.
    const T* texel(int k, int i, int j) const {
        const Mat& m = levels_[k];
        const int ii = borderIndex(i, m.cols, mode_), jj = borderIndex(j, m.rows, mode_);
        if (ii < 0 || jj < 0) return nullptr;
        return m.template ptr<T>(jj) + ii * CN;
    }

    //! An empty sum relative to texel (i, j) of level k (or the border value
    //! there), for a sum around it: kRelativeSums.
    Accumulator<T, CN> accumulatorAt(int k, int i, int j) const {
        Accumulator<T, CN> acc;
        acc.relativeTo(texel(k, i, j), border_);
        return acc;
    }

    //! Calls visit(i, texel) for i = i0, i0 + stride, ... <= i1 on row j of level k,
    //! reading straight from the row where the span lies inside the image.
    template <class Visit>
    void scanRow(int k, int j, int i0, int i1, int stride, Visit&& visit) const {
        const Mat& m = levels_[k];
        const int jj = borderIndex(j, m.rows, mode_);
        if (jj < 0) {
            for (int i = i0; i <= i1; i += stride) visit(i, (const T*)nullptr);
            return;
        }
        const T* row = m.template ptr<T>(jj);
        if (i0 >= 0 && i1 < m.cols) {
            for (int i = i0; i <= i1; i += stride) visit(i, row + i * CN);
        } else {
            for (int i = i0; i <= i1; i += stride) {
                const int ii = borderIndex(i, m.cols, mode_);
                visit(i, ii < 0 ? (const T*)nullptr : row + ii * CN);
            }
        }
    }

    //! Bilinear reconstruction at level-k coordinates (x, y).
    void bilinear(int k, R x, R y, WT* out) const {
        R wx[2], wy[2];
        const int ix = cvFloor(x), iy = cvFloor(y);
        linearWeights(x - (R)ix, wx);
        linearWeights(y - (R)iy, wy);
        separable<2>(k, ix, iy, wx, wy, out);
    }

    //! Reconstruction at level-0 coordinates with an OpenCV interpolation flag:
    //! INTER_LINEAR, INTER_CUBIC or INTER_LANCZOS4 (INTER_NEAREST is never
    //! filtered: nearest.hpp).
    void interpolate(int interpolation, R x, R y, WT* out) const {
        // Footprints are bounded well inside int's range (HomographyFootprints).
        const int ix = cvFloor(x), iy = cvFloor(y);
        const R fx = (R)ix, fy = (R)iy;
        switch (interpolation) {
        case INTER_CUBIC: {
            R wx[4], wy[4];
            cubicWeights(x - fx, wx);
            cubicWeights(y - fy, wy);
            separable<4>(0, ix - 1, iy - 1, wx, wy, out);
            return;
        }
        case INTER_LANCZOS4: {
            R wx[8], wy[8];
            lanczos4Weights(x - fx, wx);
            lanczos4Weights(y - fy, wy);
            separable<8>(0, ix - 3, iy - 3, wx, wy, out);
            return;
        }
        default: bilinear(0, x, y, out); return;
        }
    }

private:
    static void linearWeights(R f, R* w) { w[0] = R(1) - f; w[1] = f; }
    // OpenCV's bicubic kernel (A = -0.75), as in cv::remap.
    static void cubicWeights(R f, R* w) {
        const R A = R(-0.75);
        w[0] = ((A * (f + 1) - 5 * A) * (f + 1) + 8 * A) * (f + 1) - 4 * A;
        w[1] = ((A + 2) * f - (A + 3)) * f * f + 1;
        w[2] = ((A + 2) * (1 - f) - (A + 3)) * (1 - f) * (1 - f) + 1;
        w[3] = R(1) - w[0] - w[1] - w[2];
    }
    // OpenCV's 8-tap Lanczos window sinc(t) sinc(t / 4), normalised to sum 1.
    static void lanczos4Weights(R f, R* w) {
        // On a texel centre sinc is 0/0 and its limit a delta. x - floor(x)
        // rounds to 1 for a value just below an integer, so both ends count.
        constexpr R eps = std::numeric_limits<R>::epsilon();
        if (f < eps || f > R(1) - eps) {
            for (int i = 0; i < 8; ++i) w[i] = 0;
            w[f < R(0.5) ? 3 : 4] = 1;
            return;
        }
        double sum = 0;
        for (int i = 0; i < 8; ++i) {
            const double t = CV_PI * (i - 3 - (double)f);
            w[i] = (R)(4.0 * std::sin(t) * std::sin(t / 4) / (t * t));
            sum += w[i];
        }
        for (int i = 0; i < 8; ++i) w[i] = (R)(w[i] / sum);
    }

    //! The TAPS x TAPS kernel with corner (x0, y0), reading rows straight
    //! where it lies inside the level (the texels and their order are the
    //! same), relative to the texel (ix, iy) that it is centred on.
    template <int TAPS>
    void separable(int k, int x0, int y0, const R* wx, const R* wy, WT* out) const {
        // Taps of weight zero are skipped: at a centre that falls on a texel
        // they would turn a NaN or Inf neighbour into 0 * NaN = NaN.
        constexpr int kCentre = (TAPS - 1) / 2;
        Accumulator<T, CN> acc;
        const Mat& m = levels_[k];
        if (interior(k, x0, x0 + TAPS - 1, y0, y0 + TAPS - 1)) {
            acc.relativeTo(m.template ptr<T>(y0 + kCentre) + (x0 + kCentre) * CN, border_);
            InteriorSum<T, CN> sum(acc);
            for (int r = 0; r < TAPS; ++r) {
                const T* row = m.template ptr<T>(y0 + r) + x0 * CN;
                for (int c = 0; c < TAPS; ++c) {
                    const WT w = (WT)(wx[c] * wy[r]);
                    if (w != 0) sum.add(row + c * CN, w);
                }
            }
            sum.addTo(acc);
        } else {
            acc.relativeTo(texel(k, x0 + kCentre, y0 + kCentre), border_);
            for (int r = 0; r < TAPS; ++r)
                for (int c = 0; c < TAPS; ++c) {
                    const WT w = (WT)(wx[c] * wy[r]);
                    if (w != 0) acc.add(texel(k, x0 + c, y0 + r), w);
                }
        }
        acc.result(border_, out);
    }

    std::vector<Mat> levels_;
    int mode_;
    WT border_[CN];
    WT mean_[CN];
};

} // namespace mipwarp
} // namespace cv

#endif
