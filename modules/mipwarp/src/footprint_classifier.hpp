// The status of a destination pixel from its projected footprint, shared by
// every FootprintSource: what the border mode makes of a footprint outside the
// source, and the whole-period shift that keeps a footprint under a periodic
// border near the source, where float coordinates stay precise.
#ifndef MIPWARP_FOOTPRINT_CLASSIFIER_HPP
#define MIPWARP_FOOTPRINT_CLASSIFIER_HPP

#include "footprint_source.hpp"

namespace cv {
namespace mipwarp {

class FootprintClassifier {
public:
    FootprintClassifier(Size srcSize, int borderMode);

    //! The status of a pixel whose centre has no place in the source (at or
    //! behind the line at infinity, or a map entry that is not a number).
    uchar lost() const { return mode_ == BORDER_TRANSPARENT ? FOOTPRINT_SKIP : unbounded_; }

    //! Stores the footprint with centre `c` and corners `p` (P0..P3, see Quad)
    //! in `q`, moved by whole periods under BORDER_WRAP and BORDER_REFLECT*,
    //! and returns its status. `cornersValid` false marks corners that could
    //! not be placed, which make the footprint unbounded.
    template <typename R>
    uchar classify(const glm::dvec2& c, const glm::dvec2* p, bool cornersValid, Quad_<R>& q) const;

    //! The source shrunk by `margin` texels on every side, in which a footprint
    //! (centre and corners) is FOOTPRINT_FILTER under every border mode and
    //! moves by no period, so that classify() would store it as it is. False
    //! where no such box exists (a source too small, or too large to bound).
    bool interiorBox(double margin, glm::dvec2& lo, glm::dvec2& hi) const;

    //! Where the border alone decides a footprint beyond the source: under
    //! BORDER_CONSTANT one whose corners lie more than `reach` texels beyond
    //! a side of the source is FOOTPRINT_BORDER, under BORDER_TRANSPARENT one
    //! whose centre does is FOOTPRINT_SKIP (`cornersCount` false). False for
    //! the modes that extend the source. `lo`, `hi`: the source's extent.
    bool outsideDecides(uchar& status, double& reach, bool& cornersCount, glm::dvec2& lo, glm::dvec2& hi) const;

    //! The period along x and y by whose multiples classify() moves a centre
    //! past the source's edges (BORDER_WRAP and BORDER_REFLECT*), 0 where the
    //! border does not repeat.
    const glm::dvec2& period() const { return period_; }

private:
    int mode_;
    FootprintStatus unbounded_; //!< the status of a footprint without bounds
    glm::dvec2 period_; //!< the source's period along x and y, 0 where the border does not repeat
    glm::dvec2 lo_, hi_; //!< the source's extent, pixel edges included
};

} // namespace mipwarp
} // namespace cv

#endif
