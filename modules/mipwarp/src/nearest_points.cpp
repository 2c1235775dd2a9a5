// The source points of cv2's INTER_NEAREST, operation for operation. cv2 5.1
// has two implementations: float32 kernels (warp_kernels.simd.hpp) for 8U,
// 16U and 32F images of 1, 3 or 4 channels, and for every other type the
// double-precision ones of OpenCV 4 (imgwarp.cpp), whose warpAffine works in
// fixed point and whose points saturate to 16 bits. Both round half to even.
// Built with -ffp-contract=off: a fused multiply-add where cv2 has none would
// move ties (docs/cv2_parity.md).
#include "nearest.hpp"

#include <climits>
#include <cmath>
#include <vector>

namespace cv {
namespace mipwarp {
namespace {

//! Whether cv2 warps a `type` image with its float32 kernels.
bool floatKernels(int type) {
    const int depth = CV_MAT_DEPTH(type), cn = CV_MAT_CN(type);
    return (depth == CV_8U || depth == CV_16U || depth == CV_32F) && (cn == 1 || cn == 3 || cn == 4);
}

//! The pixels the float32 kernels take per vector block (two vectors of
//! float lanes): 16 in cv2's widest build of them, AVX2, and 8 on 128-bit
//! vectors. The pixels past the last whole block take their scalar code.
int floatBlock() { return checkHardwareSupport(CV_CPU_AVX2) ? 16 : 8; }

//! cvRound as x86 computes it: to nearest, ties to even; INT_MIN for NaN and
//! for what int cannot hold (cvtsd2si's own answer there).
inline int roundToInt(double v) {
#if defined(__x86_64__) || defined(_M_X64)
    return cvRound(v);
#else
    const double r = std::nearbyint(v);
    return r >= -2147483648.0 && r < 2147483648.0 ? (int)r : INT_MIN;
#endif
}

//! OpenCV's v_round of doubles, which rounds the 16-pixel vector blocks of
//! its double-precision perspective kernel: cvRound's ties to even on x86
//! (cvtpd2dq), away from zero on aarch64 (NEON's vcvtaq_s64_f64), where
//! cvRound, and so the block's scalar tail, rounds them to even (fcvtns).
//! `v` is clamped to int's range.
inline int roundVectorLane(double v) {
#if defined(__aarch64__)
    return (int)std::round(v);
#else
    return roundToInt(v);
#endif
}

//! The float kernels' rounding: the point clamped to the floats that int
//! holds, NaN to the top (as cv2 5.1 does), then rounded half to even
//! (cvRound of a float in int's range is exactly that).
inline int roundClamped(float v) {
    constexpr float kLow = -2147483648.0f, kHigh = 2147483520.0f; // the largest float below 2^31
    return cvRound(v >= kLow ? std::min(v, kHigh) : std::isnan(v) ? kHigh : kLow);
}

//! The 16-bit point of the double-precision kernels.
inline int toShort(int v) { return std::min(std::max(v, (int)SHRT_MIN), (int)SHRT_MAX); }

//! warpPerspective and warpAffine in float32: the matrix rounded to float, a
//! vector block's points through fused multiply-adds and a true division,
//! the scalar tail's in plain float arithmetic, left to right.
class FloatKernelPoints : public NearestPoints {
public:
    FloatKernelPoints(const Matx33d& toSource, bool perspective)
        : perspective_(perspective), block_(floatBlock()), hardwareFma_(checkHardwareSupport(CV_CPU_FMA3)) {
        for (int i = 0; i < 9; ++i) m_[i] = (float)toSource.val[i];
    }

    void row(int y, int width, int* ix, int* iy) const override {
        const int vectorEnd = width - width % block_;
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
        if (hardwareFma_) fusedPoints(y, vectorEnd, ix, iy);
        else
#endif
            blockPoints(y, vectorEnd, ix, iy, [](float a, float b, float c) { return std::fma(a, b, c); });
        const float* M = m_;
        for (int x = vectorEnd; x < width; ++x) {
            float sx, sy;
            if (perspective_) {
                const float w = x * M[6] + y * M[7] + M[8];
                sx = (x * M[0] + y * M[1] + M[2]) / w;
                sy = (x * M[3] + y * M[4] + M[5]) / w;
            } else {
                sx = x * M[0] + y * M[1] + M[2];
                sy = x * M[3] + y * M[4] + M[5];
            }
            ix[x] = roundClamped(sx);
            iy[x] = roundClamped(sy);
        }
    }

private:
    //! The vector blocks' points of pixels [0, end) of row y, fma(a, b, c)
    //! the fused multiply-add.
    template <class Fma>
    CV_ALWAYS_INLINE void blockPoints(int y, int end, int* ix, int* iy, Fma&& fma) const {
        const float* M = m_;
        const float mx = y * M[1] + M[2], my = y * M[4] + M[5], mw = y * M[7] + M[8];
        for (int x = 0; x < end; ++x) {
            const float fx = (float)x;
            float sx = fma(M[0], fx, mx), sy = fma(M[3], fx, my);
            if (perspective_) {
                const float w = fma(M[6], fx, mw);
                sx /= w;
                sy /= w;
            }
            ix[x] = roundClamped(sx);
            iy[x] = roundClamped(sy);
        }
    }

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    //! blockPoints with the CPU's own fused multiply-add (cv2's AVX2 kernels
    //! have it): the same roundings as std::fma, which is a library call on
    //! the baseline x86-64 this file is compiled for.
    __attribute__((target("fma"))) void fusedPoints(int y, int end, int* ix, int* iy) const {
        blockPoints(y, end, ix, iy, [](float a, float b, float c) { return __builtin_fmaf(a, b, c); });
    }
#endif

    float m_[9];
    bool perspective_;
    int block_;
    bool hardwareFma_;
};

//! warpPerspective in double: blocks of up to 32 x 32 pixels, each block's
//! row starting from h(x0, y) and adding M[0] (x - x0); 1 / w, with 0 for
//! w = 0; the point clamped to int, rounded (the block's whole groups of 16
//! as its vector code, the rest as cvRound), then saturated to 16 bits.
class DoublePerspectivePoints : public NearestPoints {
public:
    DoublePerspectivePoints(const Matx33d& toSource, Size dsize) : m_(toSource) {
        constexpr int kBlock = 32;
        const int rows = std::min(kBlock / 2, dsize.height);
        blockWidth_ = std::min(kBlock * kBlock / rows, dsize.width);
    }

    void row(int y, int width, int* ix, int* iy) const override {
        const double* M = m_.val;
        for (int x0 = 0; x0 < width; x0 += blockWidth_) {
            const double X0 = M[0] * x0 + M[1] * y + M[2], Y0 = M[3] * x0 + M[4] * y + M[5];
            const double W0 = M[6] * x0 + M[7] * y + M[8];
            const int blockWidth = std::min(blockWidth_, width - x0), vectorEnd = blockWidth - blockWidth % 16;
            for (int x1 = 0; x1 < blockWidth; ++x1) {
                double W = W0 + M[6] * x1;
                W = W ? 1. / W : 0;
                const double fX = std::max((double)INT_MIN, std::min((double)INT_MAX, (X0 + M[0] * x1) * W));
                const double fY = std::max((double)INT_MIN, std::min((double)INT_MAX, (Y0 + M[3] * x1) * W));
                ix[x0 + x1] = toShort(x1 < vectorEnd ? roundVectorLane(fX) : roundToInt(fX));
                iy[x0 + x1] = toShort(x1 < vectorEnd ? roundVectorLane(fY) : roundToInt(fY));
            }
        }
    }

private:
    Matx33d m_;
    int blockWidth_;
};

//! warpAffine in fixed point: 10 fractional bits, the row's offset and each
//! column's step rounded apart, half a unit added, then shifted down; the
//! sum wraps around as cv2's int does.
class FixedPointAffinePoints : public NearestPoints {
public:
    explicit FixedPointAffinePoints(const Matx33d& toSource) : m_(toSource) {}

    void row(int y, int width, int* ix, int* iy) const override {
        constexpr int kBits = 10, kScale = 1 << kBits;
        const double* M = m_.val;
        const unsigned X0 = (unsigned)roundToInt((M[1] * y + M[2]) * kScale) + kScale / 2;
        const unsigned Y0 = (unsigned)roundToInt((M[4] * y + M[5]) * kScale) + kScale / 2;
        for (int x = 0; x < width; ++x) {
            ix[x] = toShort((int)(X0 + (unsigned)roundToInt(M[0] * x * kScale)) >> kBits);
            iy[x] = toShort((int)(Y0 + (unsigned)roundToInt(M[3] * x * kScale)) >> kBits);
        }
    }

private:
    Matx33d m_;
};

//! remap's float maps (a CV_32FC1 pair, or CV_32FC2): each entry rounded as
//! the float kernels round it, saturated to 16 bits by the double-precision
//! ones (where NaN also goes to the top).
class FloatMapPoints : public NearestPoints {
public:
    FloatMapPoints(const Mat& map1, const Mat& map2, bool saturate) : map1_(map1), map2_(map2), saturate_(saturate) {}

    void row(int y, int width, int* ix, int* iy) const override {
        const float* a = map1_.ptr<float>(y);
        const float* b = map2_.empty() ? a + 1 : map2_.ptr<float>(y);
        const int step = map2_.empty() ? 2 : 1;
        for (int x = 0; x < width; ++x) {
            ix[x] = roundClamped(a[x * step]);
            iy[x] = roundClamped(b[x * step]);
            if (saturate_) ix[x] = toShort(ix[x]), iy[x] = toShort(iy[x]);
        }
    }

private:
    Mat map1_, map2_;
    bool saturate_;
};

//! remap's fixed-point maps (cv::convertMaps): the integer point, plus one
//! where the CV_16UC1 index's 1/32 fraction is a half or more, in 16 bits.
class FixedPointMapPoints : public NearestPoints {
public:
    FixedPointMapPoints(const Mat& map1, const Mat& map2) : map1_(map1), map2_(map2) {}

    void row(int y, int width, int* ix, int* iy) const override {
        const short* p = map1_.ptr<short>(y);
        const ushort* a = map2_.empty() ? nullptr : map2_.ptr<ushort>(y);
        constexpr int kHalf = INTER_TAB_SIZE / 2;
        for (int x = 0; x < width; ++x) {
            const int index = a ? a[x] & (INTER_TAB_SIZE2 - 1) : 0;
            ix[x] = (short)(p[2 * x] + (index % INTER_TAB_SIZE >= kHalf));
            iy[x] = (short)(p[2 * x + 1] + (index / INTER_TAB_SIZE >= kHalf));
        }
    }

private:
    Mat map1_, map2_;
};

} // namespace

std::unique_ptr<NearestPoints> perspectivePoints(const Matx33d& toSource, int type, Size dsize) {
    if (floatKernels(type)) return std::make_unique<FloatKernelPoints>(toSource, true);
    return std::make_unique<DoublePerspectivePoints>(toSource, dsize);
}

std::unique_ptr<NearestPoints> affinePoints(const Matx33d& toSource, int type) {
    if (floatKernels(type)) return std::make_unique<FloatKernelPoints>(toSource, false);
    return std::make_unique<FixedPointAffinePoints>(toSource);
}

std::unique_ptr<NearestPoints> remapPoints(const Mat& map1, const Mat& map2, int type) {
    if (map1.depth() == CV_16S) return std::make_unique<FixedPointMapPoints>(map1, map2);
    return std::make_unique<FloatMapPoints>(map1, map2, !floatKernels(type));
}

} // namespace mipwarp
} // namespace cv
