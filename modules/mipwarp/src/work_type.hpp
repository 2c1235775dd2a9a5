// The precision of one warp, chosen by the pixel type.
#ifndef MIPWARP_WORK_TYPE_HPP
#define MIPWARP_WORK_TYPE_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

//! Accumulation type, which is also the geometry's (footprints, weights,
//! blends): float, or double for CV_64F sources.
template <typename T>
using WorkType = typename std::conditional<std::is_same<T, double>::value, double, float>::type;

} // namespace mipwarp
} // namespace cv

#endif
