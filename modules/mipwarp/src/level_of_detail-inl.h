// Level of detail: which pyramid level a footprint is read at (Eq. 1, the
// area rule, the Jacobian rule), where a level-0 point lies on level k, and
// the blend between two levels.
#include "quad_measures-inl.h"

#include <cstdint>
#include <cstring>

#if defined(MIPWARP_LEVEL_OF_DETAIL_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_LEVEL_OF_DETAIL_INL_H
#undef MIPWARP_LEVEL_OF_DETAIL_INL_H
#else
#define MIPWARP_LEVEL_OF_DETAIL_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! 2^-k, the size of a level-0 texel at level k (0 <= k < 127), from its
//! exponent bits: exactly std::ldexp(1.0f, -k) without a libm call.
inline float levelScale(int k) {
    const uint32_t bits = (uint32_t)(127 - k) << 23;
    float s;
    std::memcpy(&s, &bits, sizeof s);
    return s;
}

//! Level-0 coordinate to level k: texel j of level k covers level-0 pixels
//! [j 2^k, (j+1) 2^k), so its centre is at (j + 1/2) 2^k - 1/2.
template <typename R>
inline R toLevel(R x0, int k) {
    return (x0 + R(0.5)) * (R)levelScale(k) - R(0.5);
}

//! The quad in the coordinates of level k (toLevel).
template <typename R>
inline Quad_<R> quadAtLevel(const Quad_<R>& q, int k) {
    const R s = levelScale(k);
    Quad_<R> r;
    r.centre = (q.centre + R(0.5)) * s - R(0.5);
    for (int i = 0; i < 4; ++i) r.p[i] = (q.p[i] + R(0.5)) * s - R(0.5);
    return r;
}

//! The box in the coordinates of level k: toLevel is increasing, so this is
//! the bounding box of quadAtLevel() to the bit.
template <typename R>
inline Box_<R> boxAtLevel(const Box_<R>& b, int k) {
    const R s = levelScale(k);
    return Box_<R>{(b.lo + R(0.5)) * s - R(0.5), (b.hi + R(0.5)) * s - R(0.5)};
}

//! floor(log2(x)) and ceil(log2(x)) for a positive normal float, exact from
//! its bits (std::log2 may round x just above a power of two onto it).
inline int floorLog2(float x) {
    uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return (int)(bits >> 23) - 127;
}
inline int ceilLog2(float x) {
    uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return (int)((bits + 0x7fffffu) >> 23) - 127;
}

//! Eq. 1 (LOD_PAPER): floor(log2(max(Width D_U, Height D_V) / sqrt(M))) of
//! the bounding box `b`. Not clamped.
template <typename R>
CV_ALWAYS_INLINE int lodPaper(const Box_<R>& b, int texels) {
    const float side = (float)std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
    return floorLog2(std::max(side / std::sqrt((float)texels), 1e-30f));
}

//! The area rule (LOD_AREA): the finest level where the quad covers at most
//! M texels and its box at most `maxSide`, so that a thin footprint keeps its
//! short side (docs/quality.md). Not clamped.
template <typename R>
CV_ALWAYS_INLINE int lodArea(R area, const Box_<R>& b, int texels, float maxSide) {
    const float side = (float)std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
    // ceil(log2(x) / 2) = ceil(ceil(log2(x)) / 2), and ceil(n / 2) = (n + 1) >> 1.
    const int byArea = (ceilLog2(std::max((float)area / (float)texels, 1e-30f)) + 1) >> 1;
    const int bySide = ceilLog2(std::max(side / maxSide, 1e-30f));
    return std::max(byArea, bySide);
}

//! lambda = log2 of a footprint's axis `length` in level-0 texels.
template <typename R>
CV_ALWAYS_INLINE R lodOfLength(R length) {
    return std::log2(std::max(length, R(1e-30)));
}

//! The Jacobian rule (FILTER_TRILINEAR, as OpenGL): lodOfLength of the
//! longer of the Jacobian's columns.
template <typename R>
CV_ALWAYS_INLINE R lodJacobian(const Quad_<R>& q) {
    const auto J = quadJacobian(q);
    return lodOfLength(std::max(glm::length(J[0]), glm::length(J[1])));
}

//! The level a footprint filter reads for a level of detail: lambda clamped to the pyramid.
inline int levelOf(int lambda, int top) { return std::min(std::max(lambda, 0), top); }

//! The linear blend between the two levels around lambda (Williams 1983;
//! pbrt for EWA), lambda clamped to the top: atLevel(k, out) reads level k,
//! and lambda <= 0, magnification, is magnified(out).
template <typename WT, int CN, typename R, class AtLevel, class Magnified>
inline void blendLevels(R lambda, int top, WT* out, AtLevel&& atLevel, Magnified&& magnified) {
    lambda = std::min(lambda, (R)top);
    if (!(lambda > 0)) return magnified(out);
    const int k = std::min((int)lambda, top - 1);
    const R f = lambda - (R)k;
    WT fine[CN], coarse[CN];
    atLevel(k, fine);
    atLevel(k + 1, coarse);
    for (int c = 0; c < CN; ++c) out[c] = fine[c] + (WT)f * (coarse[c] - fine[c]);
}

MIPWARP_SIMD_END

#endif
