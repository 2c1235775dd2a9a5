// The pyramid's shape, said once for the Mipmap that builds it and for the
// WarpPlan that picks a level of it before it is built.
#ifndef MIPWARP_PYRAMID_SHAPE_HPP
#define MIPWARP_PYRAMID_SHAPE_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

//! The levels of a pyramid of a source of `size`, down to 1 x 1 (level i + 1
//! is ((w_i + 1) / 2, (h_i + 1) / 2), mipwarp.hpp's Mipmap).
inline int pyramidLevels(Size size) {
    int count = 1;
    for (int side = std::max(size.width, size.height); side > 1; side = (side + 1) / 2) ++count;
    return count;
}

} // namespace mipwarp
} // namespace cv

#endif
