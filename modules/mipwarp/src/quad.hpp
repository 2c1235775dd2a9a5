// The footprint of a destination pixel in the source, and the level of detail
// at which each filter reads it.
#ifndef MIPWARP_FOOTPRINT_HPP
#define MIPWARP_FOOTPRINT_HPP

#include "precomp.hpp"

#include <glm/glm.hpp>

#include <cstdint>
#include <cstring>

namespace cv {
namespace mipwarp {

//! A 2-D point in R, the geometry's precision: float for every depth but
//! CV_64F, whose footprints, weights and blends are double.
template <typename R>
using Vec2 = glm::vec<2, R, glm::defaultp>;

//! A destination pixel's unit square mapped into level-0 texel coordinates:
//! the projected centre and the corners P0..P3, clockwise on the screen from
//! the top-left (x - 1/2, y - 1/2). Under a homography the quad is convex.
template <typename R>
struct Quad_ {
    Vec2<R> centre;
    Vec2<R> p[4];
};
using Quad = Quad_<float>;

template <typename R>
inline R cross(Vec2<R> a, Vec2<R> b) {
    return a.x * b.y - a.y * b.x;
}

//! Area in level-0 texels (half the cross product of the diagonals).
template <typename R>
inline R quadArea(const Quad_<R>& q) {
    return R(0.5) * std::abs(cross(q.p[2] - q.p[0], q.p[3] - q.p[1]));
}

//! Central differences of the quad's corners: the Jacobian of the
//! destination-to-source map at the pixel, columns d(u,v)/dx and d(u,v)/dy.
template <typename R>
inline glm::mat<2, 2, R, glm::defaultp> quadJacobian(const Quad_<R>& q) {
    return glm::mat<2, 2, R, glm::defaultp>(R(0.5) * (q.p[1] - q.p[0] + q.p[2] - q.p[3]),
                                             R(0.5) * (q.p[3] - q.p[0] + q.p[2] - q.p[1]));
}

template <typename R>
struct Box_ {
    Vec2<R> lo, hi;
};
using Box = Box_<float>;

template <typename R>
CV_ALWAYS_INLINE Box_<R> boundingBox(const Quad_<R>& q) {
    Box_<R> b{q.p[0], q.p[0]};
    for (int i = 1; i < 4; ++i) {
        b.lo = glm::min(b.lo, q.p[i]);
        b.hi = glm::max(b.hi, q.p[i]);
    }
    return b;
}

//! 2^-k, the size of a level-0 texel at level k (0 <= k < 127), built from its
//! exponent bits: exactly std::ldexp(1.0f, -k), which is a libm call per use.
inline float levelScale(int k) {
    const uint32_t bits = (uint32_t)(127 - k) << 23;
    float s;
    std::memcpy(&s, &bits, sizeof s);
    return s;
}

//! Level-0 coordinate to the coordinate of level k: texel j of level k covers
//! level-0 pixels [j 2^k, (j+1) 2^k), so its centre is at (j + 1/2) 2^k - 1/2.
template <typename R>
inline R toLevel(R x0, int k) {
    return (x0 + R(0.5)) * (R)levelScale(k) - R(0.5);
}

//! The quad in the coordinates of level k (see toLevel).
template <typename R>
inline Quad_<R> quadAtLevel(const Quad_<R>& q, int k) {
    const R s = levelScale(k);
    Quad_<R> r;
    r.centre = (q.centre + R(0.5)) * s - R(0.5);
    for (int i = 0; i < 4; ++i) r.p[i] = (q.p[i] + R(0.5)) * s - R(0.5);
    return r;
}

//! The box of level-0 coordinates in the coordinates of level k: toLevel is
//! increasing, so this is the bounding box of quadAtLevel() to the bit.
template <typename R>
inline Box_<R> boxAtLevel(const Box_<R>& b, int k) {
    const R s = levelScale(k);
    return Box_<R>{(b.lo + R(0.5)) * s - R(0.5), (b.hi + R(0.5)) * s - R(0.5)};
}

//! floor(log2(x)) and ceil(log2(x)) for a positive normal float, from its
//! exponent bits (and, rounding up, whether any mantissa bit is set): exact,
//! where std::log2 is a libm call per pixel that may round x just above a
//! power of two down onto it.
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

//! Eq. 1: lambda = floor(log2(max(Width D_U, Height D_V) / sqrt(M))), the
//! level at which the longest side of the bounding box `b` spans sqrt(M) to
//! 2 sqrt(M) texels. Not clamped.
template <typename R>
inline int lodPaper(const Box_<R>& b, int texels) {
    const float side = (float)std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
    return floorLog2(std::max(side / std::sqrt((float)texels), 1e-30f));
}

//! The finest level at which a quad of `area` texels with bounding box `b`
//! covers at most M texels (its area over 4^lambda) and its box is at most
//! `maxSide` texels long, so that a long thin footprint keeps its short side
//! instead of being read at the level its long side asks for (Eq. 1); the
//! tent cover (EdgeCoverage) reads such a footprint even where it is thinner
//! than a texel. Not clamped.
template <typename R>
inline int lodArea(R area, const Box_<R>& b, int texels, float maxSide) {
    const float side = (float)std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
    // ceil(log2(x) / 2) = ceil(ceil(log2(x)) / 2), and ceil(n / 2) = (n + 1) >> 1.
    const int byArea = (ceilLog2(std::max((float)area / (float)texels, 1e-30f)) + 1) >> 1;
    const int bySide = ceilLog2(std::max(side / maxSide, 1e-30f));
    return std::max(byArea, bySide);
}

} // namespace mipwarp
} // namespace cv

#endif
