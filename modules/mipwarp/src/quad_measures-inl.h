// What the filters measure of a quad: its area, its Jacobian and its box.
#include "quad.hpp"
#include "simd_build.hpp"

#if defined(MIPWARP_QUAD_MEASURES_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_QUAD_MEASURES_INL_H
#undef MIPWARP_QUAD_MEASURES_INL_H
#else
#define MIPWARP_QUAD_MEASURES_INL_H
#endif

MIPWARP_SIMD_BEGIN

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
CV_ALWAYS_INLINE Box_<R> boundingBox(const Quad_<R>& q) {
    Box_<R> b{q.p[0], q.p[0]};
    for (int i = 1; i < 4; ++i) {
        b.lo = glm::min(b.lo, q.p[i]);
        b.hi = glm::max(b.hi, q.p[i]);
    }
    return b;
}

MIPWARP_SIMD_END

#endif
