// A destination pixel's footprint in the source: its unit square mapped into
// level-0 texel coordinates (the paper's quad P0 P1 P2 P3), and its bounding box.
#ifndef MIPWARP_QUAD_HPP
#define MIPWARP_QUAD_HPP

#include "precomp.hpp"

#include <glm/glm.hpp>

namespace cv {
namespace mipwarp {

//! A 2-D point in R, the geometry's precision (WorkType).
template <typename R>
using Vec2 = glm::vec<2, R, glm::defaultp>;

//! The projected centre and the corners P0..P3, clockwise on the screen from
//! the top-left (x - 1/2, y - 1/2). Under a homography the quad is convex.
template <typename R>
struct Quad_ {
    Vec2<R> centre;
    Vec2<R> p[4];
};
using Quad = Quad_<float>;

template <typename R>
struct Box_ {
    Vec2<R> lo, hi;
};
using Box = Box_<float>;

} // namespace mipwarp
} // namespace cv

#endif
