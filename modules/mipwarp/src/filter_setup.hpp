// What every filter kernel of one warp call shares, set up once per call.
#ifndef MIPWARP_FILTER_SETUP_HPP
#define MIPWARP_FILTER_SETUP_HPP

#include "quad.hpp"
#include "weights.hpp"

namespace cv {
namespace mipwarp {

struct FilterSetup {
    WarpParams params;
    int interpolation; //!< INTER_LINEAR, INTER_CUBIC or INTER_LANCZOS4
    //! Destination pixels that already hold OpenCV's interpolation (a
    //! WarpPlan's region, opencv_interpolation.hpp): those whose footprint
    //! holds at most a texel are left as they are, and in the hand-over band
    //! it is the filter's partner, under every flag.
    Rect interpolated;
    //! The call's destination-to-source map where it is affine, so that every
    //! footprint is the same parallelogram (FootprintSource::affineMap); else null.
    const glm::dmat3* affine = nullptr;
    //! Whether the default filter may take an affine call's weights from
    //! phase tables (filter_gaussian_tables-inl.h): false where
    //! MIPWARP_FILTER=EXACT asks for the exact filter, the tables' oracle
    //! (exactFilterAsked, kernel_builds.hpp).
    bool phaseTables = true;

    //! The hand-over's partner is mipwarp's own bilinear interpolation, which
    //! the lanes compute with the filter: INTER_LINEAR where OpenCV's warp
    //! filled no region (the region holds every pixel of the band).
    bool bilinearPartner() const { return interpolation == INTER_LINEAR && interpolated.empty(); }

private:
    WeightTable custom_; //!< Eq. 3's table for an alpha other than the default, built for this call only

public:
    const WeightTable& distanceWeights; //!< Eq. 3 for FILTER_GAUSSIAN

    // The table of the default alpha is built once per process (an
    // immutable, thread-safe static): its 257 calls of exp and those of the
    // former EWA table were a fifth of the fixed cost of a call (callgrind, a
    // 4x4 warp).
    FilterSetup(const WarpParams& p, int interp)
        : params(p), interpolation(interp), distanceWeights(distanceTable(p.alpha, custom_)) {}
    FilterSetup(const FilterSetup&) = delete;
    FilterSetup& operator=(const FilterSetup&) = delete;

private:
    static const WeightTable& distanceTable(float alpha, WeightTable& custom) {
        static const float kDefault = WarpParams().alpha;
        static const WeightTable byDefault = WeightTable::exponential(kDefault);
        if (alpha == kDefault) return byDefault;
        custom = WeightTable::exponential(alpha);
        return custom;
    }
};

} // namespace mipwarp
} // namespace cv

#endif
