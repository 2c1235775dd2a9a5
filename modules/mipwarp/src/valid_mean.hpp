// The mean of a pyramid parent's children that are not NaN. A NaN texel of a
// float source is a hole (a depth map's, an elevation raster's): the levels
// above leave it out, so that it reaches only the pixels whose footprint
// reads it on its own level, not every pixel that reads a coarse level
// (issue 32; docs/reliability.md, "Defined output"). The pyramid calls it
// only where its plain mean came out NaN (mipmap.cpp's odd edges,
// pyramid_reduce-inl.h's means of four), so that a source without NaN is
// reduced as before, to the bit.
#ifndef MIPWARP_VALID_MEAN_HPP
#define MIPWARP_VALID_MEAN_HPP

#include <cmath>
#include <limits>

namespace cv {
namespace mipwarp {

//! The weighted mean of those of the n children t[i] (weights w[i], a zero
//! weight for a child that is not there) that are not NaN, renormalised over
//! them; NaN where all are NaN. Taken as the first of them plus the weighted
//! mean of the others' differences from it, so that equal children give
//! exactly their value, as the plain means do; from 0 where that child is
//! infinite, whose difference from an infinity of either sign would be NaN
//! (infinities of both signs still give NaN).
inline double meanOfValid(const double* t, const double* w, int n) {
    int first = 0;
    while (first < n && (std::isnan(t[first]) || w[first] == 0)) ++first;
    if (first == n) return std::numeric_limits<double>::quiet_NaN();
    const double base = std::isinf(t[first]) ? 0.0 : t[first];
    double sum = 0, weight = 0;
    for (int i = first; i < n; ++i)
        if (!std::isnan(t[i]) && w[i] != 0) {
            sum += w[i] * (t[i] - base);
            weight += w[i];
        }
    return base + sum / weight;
}

} // namespace mipwarp
} // namespace cv

#endif
