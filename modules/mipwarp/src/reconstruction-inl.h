// Point reconstruction on a level: bilinear (the footprint filters' fallback
// and FILTER_TRILINEAR's reads) and OpenCV's INTER_LINEAR, INTER_CUBIC and
// INTER_LANCZOS4 kernels for magnification, as cv::remap weighs them.
#include "block_sums-inl.h"

#include <limits>

#if defined(MIPWARP_RECONSTRUCTION_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_RECONSTRUCTION_INL_H
#undef MIPWARP_RECONSTRUCTION_INL_H
#else
#define MIPWARP_RECONSTRUCTION_INL_H
#endif

MIPWARP_SIMD_BEGIN

template <typename R>
inline void linearWeights(R f, R* w) {
    w[0] = R(1) - f;
    w[1] = f;
}

//! OpenCV's bicubic kernel (A = -0.75), as in cv::remap.
template <typename R>
inline void cubicWeights(R f, R* w) {
    const R A = R(-0.75);
    w[0] = ((A * (f + 1) - 5 * A) * (f + 1) + 8 * A) * (f + 1) - 4 * A;
    w[1] = ((A + 2) * f - (A + 3)) * f * f + 1;
    w[2] = ((A + 2) * (1 - f) - (A + 3)) * (1 - f) * (1 - f) + 1;
    w[3] = R(1) - w[0] - w[1] - w[2];
}

//! OpenCV's 8-tap Lanczos window sinc(t) sinc(t / 4), normalised to sum 1.
template <typename R>
inline void lanczos4Weights(R f, R* w) {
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

//! The TAPS x TAPS kernel of level k with corner (x0, y0), relative to the
//! texel it is centred on; rows read straight where they lie inside the level
//! (the texels and their order are the same). Taps of weight zero are
//! skipped: 0 * NaN would be NaN.
template <int TAPS, typename T, int CN>
inline void separable(const Texture<T, CN>& tex, int k, int x0, int y0, const WorkType<T>* wx, const WorkType<T>* wy,
               WorkType<T>* out) {
    using WT = WorkType<T>;
    constexpr int kCentre = (TAPS - 1) / 2;
    Accumulator<T, CN> acc;
    if (tex.readable(k, x0, x0 + TAPS - 1, y0, y0 + TAPS - 1)) {
        acc.relativeTo(tex.row(k, y0 + kCentre) + (x0 + kCentre) * CN, tex.borderValue());
        InteriorSum<T, CN> sum(acc);
        for (int r = 0; r < TAPS; ++r) {
            const T* row = tex.row(k, y0 + r) + x0 * CN;
            for (int c = 0; c < TAPS; ++c) {
                const WT w = (WT)(wx[c] * wy[r]);
                if (w != 0) sum.add(row + c * CN, w);
            }
        }
        sum.addTo(acc);
    } else {
        acc.relativeTo(tex.texel(k, x0 + kCentre, y0 + kCentre), tex.borderValue());
        for (int r = 0; r < TAPS; ++r)
            for (int c = 0; c < TAPS; ++c) {
                const WT w = (WT)(wx[c] * wy[r]);
                if (w != 0) acc.add(tex.texel(k, x0 + c, y0 + r), w);
            }
    }
    acc.result(tex.borderValue(), out);
}

//! Bilinear reconstruction at level-k coordinates (x, y); out of line, as the
//! footprint filters' rare fallback.
template <typename T, int CN>
MIPWARP_NOINLINE void bilinear(const Texture<T, CN>& tex, int k, WorkType<T> x, WorkType<T> y, WorkType<T>* out) {
    using R = WorkType<T>;
    R wx[2], wy[2];
    const int ix = cvFloor(x), iy = cvFloor(y);
    linearWeights(x - (R)ix, wx);
    linearWeights(y - (R)iy, wy);
    separable<2>(tex, k, ix, iy, wx, wy, out);
}

//! The TAPS x TAPS kernel of level 0 around level-0 point (x, y), its 1-D
//! weights from weights(fraction, w).
template <int TAPS, typename T, int CN, class Weights>
inline void kernelAt(const Texture<T, CN>& tex, WorkType<T> x, WorkType<T> y, Weights&& weights, WorkType<T>* out) {
    using R = WorkType<T>;
    constexpr int kBefore = TAPS / 2 - 1; //!< taps before the texel at or left of (x, y)
    const int ix = cvFloor(x), iy = cvFloor(y);
    R wx[TAPS], wy[TAPS];
    weights(x - (R)ix, wx);
    weights(y - (R)iy, wy);
    separable<TAPS>(tex, 0, ix - kBefore, iy - kBefore, wx, wy, out);
}

//! Reconstruction at level-0 coordinates with an OpenCV interpolation flag:
//! INTER_LINEAR, INTER_CUBIC or INTER_LANCZOS4 (INTER_NEAREST is never
//! filtered: nearest.hpp). Footprints are bounded well inside int's range
//! (FootprintClassifier).
template <typename T, int CN>
inline void interpolate(const Texture<T, CN>& tex, int interpolation, WorkType<T> x, WorkType<T> y,
                        WorkType<T>* out) {
    using R = WorkType<T>;
    switch (interpolation) {
    case INTER_CUBIC: return kernelAt<4>(tex, x, y, [](R f, R* w) { cubicWeights(f, w); }, out);
    case INTER_LANCZOS4: return kernelAt<8>(tex, x, y, [](R f, R* w) { lanczos4Weights(f, w); }, out);
    default: return bilinear(tex, 0, x, y, out);
    }
}

MIPWARP_SIMD_END

#endif
