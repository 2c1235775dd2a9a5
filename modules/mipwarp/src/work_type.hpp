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

//! f(T()) for the element type T of `depth`, one of the five that are
//! filtered (CV_8U, CV_16U, CV_16S, CV_32F, CV_64F).
template <class F>
void withDepth(int depth, F&& f) {
    switch (depth) {
    case CV_8U: return f(uchar());
    case CV_16U: return f(ushort());
    case CV_16S: return f(short());
    case CV_32F: return f(float());
    default: return f(double());
    }
}

} // namespace mipwarp
} // namespace cv

#endif
