// Read access to the pyramid: texels with border extrapolation at any level,
// row scans for the footprint filters, and point reconstruction (nearest,
// bilinear, bicubic, Lanczos) for magnification and for the trilinear filter.
#ifndef MIPWARP_TEXTURE_HPP
#define MIPWARP_TEXTURE_HPP

#include "border.hpp"
#include "precomp.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <vector>

namespace cv {
namespace mipwarp {

//! Accumulation type: float, or double for CV_64F sources.
template <typename T>
using WorkType = typename std::conditional<std::is_same<T, double>::value, double, float>::type;

//! A weighted sum of texels. Texels of the constant border only add weight;
//! the border value joins in at the end, so the scan needs no branch on it.
template <typename T, int CN>
struct Accumulator {
    using WT = WorkType<T>;
    WT sum[CN] = {};
    WT weight = 0;       //!< weight of texels inside the image
    WT borderWeight = 0; //!< weight of BORDER_CONSTANT texels

    void add(const T* texel, WT w) {
        if (texel) addInside(texel, w);
        else borderWeight += w;
    }
    //! add() for a texel known to lie inside the image.
    void addInside(const T* texel, WT w) {
        for (int c = 0; c < CN; ++c) sum[c] += w * (WT)texel[c];
        weight += w;
    }
    WT total() const { return weight + borderWeight; }
    //! The normalised sum (Eq. 2); the caller checks total() > 0.
    void result(const WT* borderValue, WT* out) const {
        const WT norm = WT(1) / total();
        for (int c = 0; c < CN; ++c) out[c] = (sum[c] + borderWeight * borderValue[c]) * norm;
    }
};


template <typename T, int CN>
class Texture {
public:
    using WT = WorkType<T>;

    Texture(const Mipmap& pyramid, int borderMode, const Scalar& borderValue) : mode_(borderMode) {
        for (int k = 0; k < pyramid.levels(); ++k) levels_.push_back(pyramid.level(k));
        for (int c = 0; c < CN; ++c) border_[c] = (WT)borderValue[c];
        const T* topTexel = levels_.back().template ptr<T>(0);
        for (int c = 0; c < CN; ++c) mean_[c] = (WT)topTexel[c];
    }

    int top() const { return (int)levels_.size() - 1; }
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

    //! Level k of the pyramid, for the row kernels that read its rows themselves.
    const Mat& level(int k) const { return levels_[k]; }

    //! Bilinear reconstruction at level-k coordinates (x, y).
    void bilinear(int k, float x, float y, WT* out) const {
        float wx[2], wy[2];
        const int ix = cvFloor(x), iy = cvFloor(y);
        linearWeights(x - (float)ix, wx);
        linearWeights(y - (float)iy, wy);
        separable<2>(k, ix, iy, wx, wy, out);
    }

    //! Reconstruction at level-0 coordinates with an OpenCV interpolation flag
    //! (INTER_NEAREST, INTER_LINEAR, INTER_CUBIC or INTER_LANCZOS4).
    void interpolate(int interpolation, float x, float y, WT* out) const {
        // Footprints are bounded well inside int's range (HomographyFootprints).
        const int ix = cvFloor(x), iy = cvFloor(y);
        const float fx = (float)ix, fy = (float)iy;
        switch (interpolation) {
        case INTER_NEAREST: {
            const T* t = texel(0, cvRound(x), cvRound(y));
            for (int c = 0; c < CN; ++c) out[c] = t ? (WT)t[c] : border_[c];
            return;
        }
        case INTER_CUBIC: {
            float wx[4], wy[4];
            cubicWeights(x - fx, wx);
            cubicWeights(y - fy, wy);
            separable<4>(0, ix - 1, iy - 1, wx, wy, out);
            return;
        }
        case INTER_LANCZOS4: {
            float wx[8], wy[8];
            lanczos4Weights(x - fx, wx);
            lanczos4Weights(y - fy, wy);
            separable<8>(0, ix - 3, iy - 3, wx, wy, out);
            return;
        }
        default: bilinear(0, x, y, out); return;
        }
    }

private:
    static void linearWeights(float f, float* w) { w[0] = 1.f - f; w[1] = f; }
    // OpenCV's bicubic kernel (A = -0.75), as in cv::remap.
    static void cubicWeights(float f, float* w) {
        const float A = -0.75f;
        w[0] = ((A * (f + 1) - 5 * A) * (f + 1) + 8 * A) * (f + 1) - 4 * A;
        w[1] = ((A + 2) * f - (A + 3)) * f * f + 1;
        w[2] = ((A + 2) * (1 - f) - (A + 3)) * (1 - f) * (1 - f) + 1;
        w[3] = 1.f - w[0] - w[1] - w[2];
    }
    // OpenCV's 8-tap Lanczos window sinc(t) sinc(t / 4), normalised to sum 1.
    static void lanczos4Weights(float f, float* w) {
        // On a texel centre sinc is 0/0 and its limit a delta. x - floor(x)
        // rounds to 1 for a float just below an integer, so both ends count.
        if (f < FLT_EPSILON || f > 1.f - FLT_EPSILON) {
            for (int i = 0; i < 8; ++i) w[i] = 0.f;
            w[f < 0.5f ? 3 : 4] = 1.f;
            return;
        }
        double sum = 0;
        for (int i = 0; i < 8; ++i) {
            const double t = CV_PI * (i - 3 - f);
            w[i] = (float)(4.0 * std::sin(t) * std::sin(t / 4) / (t * t));
            sum += w[i];
        }
        for (int i = 0; i < 8; ++i) w[i] = (float)(w[i] / sum);
    }

    //! The TAPS x TAPS kernel with corner (x0, y0), reading rows straight
    //! where it lies inside the level (the texels and their order are the same).
    template <int TAPS>
    void separable(int k, int x0, int y0, const float* wx, const float* wy, WT* out) const {
        // Taps of weight zero are skipped: at a centre that falls on a texel
        // they would turn a NaN or Inf neighbour into 0 * NaN = NaN.
        Accumulator<T, CN> acc;
        const Mat& m = levels_[k];
        if (x0 >= 0 && y0 >= 0 && x0 + TAPS <= m.cols && y0 + TAPS <= m.rows) {
            if (wideKernel<TAPS>(m, x0, y0, wx, wy, acc)) return acc.result(border_, out);
            for (int r = 0; r < TAPS; ++r) {
                const T* row = m.template ptr<T>(y0 + r) + x0 * CN;
                for (int c = 0; c < TAPS; ++c) {
                    const WT w = (WT)(wx[c] * wy[r]);
                    if (w != 0) acc.addInside(row + c * CN, w);
                }
            }
        } else {
            for (int r = 0; r < TAPS; ++r)
                for (int c = 0; c < TAPS; ++c) {
                    const WT w = (WT)(wx[c] * wy[r]);
                    if (w != 0) acc.add(texel(k, x0 + c, y0 + r), w);
                }
        }
        acc.result(border_, out);
    }

    //! The interior kernel of 8-bit texels of 3 or 4 channels, all channels of
    //! a texel in one vector: lane c does the scalar loop's arithmetic for
    //! channel c in the same order (mul then add, no fused multiply-add), so
    //! the sum is the same to the bit. A 3-channel texel is read as 4 bytes,
    //! so the kernel needs a texel to its right; false where it has none.
    template <int TAPS>
    static bool wideKernel(const Mat& m, int x0, int y0, const float* wx, const float* wy, Accumulator<T, CN>& acc) {
#if CV_SIMD128
        if constexpr (std::is_same<T, uchar>::value && (CN == 3 || CN == 4)) {
            if (CN == 3 && x0 + TAPS >= m.cols) return false;
            v_float32x4 sum = v_setzero_f32();
            for (int r = 0; r < TAPS; ++r) {
                const uchar* row = m.ptr<uchar>(y0 + r) + x0 * CN;
                for (int c = 0; c < TAPS; ++c) {
                    const float w = wx[c] * wy[r];
                    // Through an aligned word: v_load_expand_q reads its 4 bytes
                    // as an int, which a texel of 3 bytes may not be aligned for
                    // (undefined behaviour that UBSan reports).
                    alignas(int) uchar word[4];
                    std::memcpy(word, row + c * CN, 4);
                    const v_float32x4 texel = v_cvt_f32(v_reinterpret_as_s32(v_load_expand_q(word)));
                    sum = sum + v_setall_f32(w) * texel;
                    acc.weight += w;
                }
            }
            float lanes[4];
            v_store(lanes, sum);
            for (int c = 0; c < CN; ++c) acc.sum[c] = lanes[c];
            return true;
        }
#endif
        (void)m, (void)x0, (void)y0, (void)wx, (void)wy, (void)acc;
        return false;
    }

    std::vector<Mat> levels_;
    int mode_;
    WT border_[CN];
    WT mean_[CN];
};

} // namespace mipwarp
} // namespace cv

#endif
