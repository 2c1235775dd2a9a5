// What every filter kernel of one warp call shares, computed once per call.
#ifndef MIPWARP_FILTER_SETUP_HPP
#define MIPWARP_FILTER_SETUP_HPP

#include "weights.hpp"

namespace cv {
namespace mipwarp {

struct FilterSetup {
    WarpParams params;
    int interpolation;        //!< INTER_LINEAR, INTER_CUBIC or INTER_LANCZOS4
    WeightTable distanceWeights; //!< Eq. 3 for FILTER_GAUSSIAN
    WeightTable ewaWeights;      //!< for FILTER_EWA

    FilterSetup(const WarpParams& p, int interp)
        : params(p), interpolation(interp), distanceWeights(WeightTable::exponential(p.alpha)),
          ewaWeights(WeightTable::gaussianOfSquaredRadius(kEwaAlpha)) {}

    //! Heckbert's and pbrt's EWA Gaussian exp(-2 r^2) over a pixel of radius 1.
    static constexpr float kEwaAlpha = 2.0f;
};

} // namespace mipwarp
} // namespace cv

#endif
