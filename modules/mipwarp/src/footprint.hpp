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

//! A destination pixel's unit square mapped into level-0 texel coordinates:
//! the projected centre and the corners P0..P3, clockwise on the screen from
//! the top-left (x - 1/2, y - 1/2). Under a homography the quad is convex.
struct Quad {
    glm::vec2 centre;
    glm::vec2 p[4];
};

inline float cross(glm::vec2 a, glm::vec2 b) { return a.x * b.y - a.y * b.x; }

//! Area in level-0 texels (half the cross product of the diagonals).
inline float quadArea(const Quad& q) { return 0.5f * std::abs(cross(q.p[2] - q.p[0], q.p[3] - q.p[1])); }

//! Central differences of the quad's corners: the Jacobian of the
//! destination-to-source map at the pixel, columns d(u,v)/dx and d(u,v)/dy.
inline glm::mat2 quadJacobian(const Quad& q) {
    return glm::mat2(0.5f * (q.p[1] - q.p[0] + q.p[2] - q.p[3]), 0.5f * (q.p[3] - q.p[0] + q.p[2] - q.p[1]));
}

struct Box {
    glm::vec2 lo, hi;
};

CV_ALWAYS_INLINE Box boundingBox(const Quad& q) {
    Box b{q.p[0], q.p[0]};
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
inline float toLevel(float x0, int k) { return (x0 + 0.5f) * levelScale(k) - 0.5f; }

//! The quad in the coordinates of level k (see toLevel).
inline Quad quadAtLevel(const Quad& q, int k) {
    const float s = levelScale(k);
    Quad r;
    r.centre = (q.centre + 0.5f) * s - 0.5f;
    for (int i = 0; i < 4; ++i) r.p[i] = (q.p[i] + 0.5f) * s - 0.5f;
    return r;
}

//! The box of level-0 coordinates in the coordinates of level k: toLevel is
//! increasing, so this is the bounding box of quadAtLevel() to the bit.
inline Box boxAtLevel(const Box& b, int k) {
    const float s = levelScale(k);
    return Box{(b.lo + 0.5f) * s - 0.5f, (b.hi + 0.5f) * s - 0.5f};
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
inline int lodPaper(const Box& b, int texels) {
    const float side = std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
    return floorLog2(std::max(side / std::sqrt((float)texels), 1e-30f));
}

//! The finest level at which a quad of `area` texels with bounding box `b`
//! covers at most M texels (its area over 4^lambda) and its box is at most
//! `maxSide` texels long, so that a long thin footprint keeps its short side
//! instead of being read at the level its long side asks for (Eq. 1); the
//! tent cover (EdgeCoverage) reads such a footprint even where it is thinner
//! than a texel. Not clamped.
inline int lodArea(float area, const Box& b, int texels, float maxSide) {
    const float side = std::max(b.hi.x - b.lo.x, b.hi.y - b.lo.y);
    // ceil(log2(x) / 2) = ceil(ceil(log2(x)) / 2), and ceil(n / 2) = (n + 1) >> 1.
    const int byArea = (ceilLog2(std::max(area / (float)texels, 1e-30f)) + 1) >> 1;
    const int bySide = ceilLog2(std::max(side / maxSide, 1e-30f));
    return std::max(byArea, bySide);
}

} // namespace mipwarp
} // namespace cv

#endif
