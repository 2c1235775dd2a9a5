// What every filter kernel of one warp call shares, set up once per call.
#ifndef MIPWARP_FILTER_SETUP_HPP
#define MIPWARP_FILTER_SETUP_HPP

#include "weights.hpp"

namespace cv {
namespace mipwarp {

struct FilterSetup {
    WarpParams params;
    int interpolation; //!< INTER_LINEAR, INTER_CUBIC or INTER_LANCZOS4

private:
    WeightTable custom_; //!< Eq. 3's table for an alpha other than the default, built for this call only

public:
    const WeightTable& distanceWeights; //!< Eq. 3 for FILTER_GAUSSIAN
    const WeightTable& ewaWeights;      //!< for FILTER_EWA

    // The tables of the default alpha and of EWA are built once per process
    // (immutable, thread-safe statics): their 514 calls of exp were a fifth of
    // the fixed cost of a call (callgrind, a 4x4 warp).
    FilterSetup(const WarpParams& p, int interp)
        : params(p), interpolation(interp), distanceWeights(distanceTable(p.alpha, custom_)),
          ewaWeights(ewaTable()) {}
    FilterSetup(const FilterSetup&) = delete;
    FilterSetup& operator=(const FilterSetup&) = delete;

    //! Heckbert's and pbrt's EWA Gaussian exp(-2 r^2) over a pixel of radius 1.
    static constexpr float kEwaAlpha = 2.0f;

private:
    static const WeightTable& distanceTable(float alpha, WeightTable& custom) {
        static const float kDefault = WarpParams().alpha;
        static const WeightTable byDefault = WeightTable::exponential(kDefault);
        if (alpha == kDefault) return byDefault;
        custom = WeightTable::exponential(alpha);
        return custom;
    }
    static const WeightTable& ewaTable() {
        static const WeightTable table = WeightTable::gaussianOfSquaredRadius(kEwaAlpha);
        return table;
    }
};

} // namespace mipwarp
} // namespace cv

#endif
