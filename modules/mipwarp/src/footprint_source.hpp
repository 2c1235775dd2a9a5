// The footprints' interface: what the kernels read of the destination pixels'
// footprints, whatever produces them (a homography, remap's maps).
#ifndef MIPWARP_FOOTPRINT_SOURCE_HPP
#define MIPWARP_FOOTPRINT_SOURCE_HPP

#include "quad.hpp"

namespace cv {
namespace mipwarp {

//! What to do with one destination pixel, decided with its footprint.
enum FootprintStatus : uchar {
    FOOTPRINT_FILTER = 0, //!< filter the quad
    FOOTPRINT_SKIP,       //!< leave the pixel untouched (BORDER_TRANSPARENT)
    FOOTPRINT_BORDER,     //!< write the border value (BORDER_CONSTANT)
    FOOTPRINT_MEAN        //!< unbounded footprint under a periodic or extending border: the image's mean
};

//! Pixels of a row whose footprints are their unit squares under one
//! homography and lie inside the source: every status is FOOTPRINT_FILTER and
//! no footprint moves by a period, so a row kernel may shade them from the
//! matrix alone.
struct ProjectiveRun {
    Range xs;             //!< empty where no such run is known
    glm::dmat3 toSource;  //!< destination to source
    //! toSource maps every pixel of the row, inside xs or not, to its
    //! footprint's centre and corners (a homography's footprints, before
    //! the classifier's statuses and whole-period moves).
    bool wholeRow = true;
};

//! Pixels of a row that may read the source: those outside `xs` all have the
//! status `outside` (FOOTPRINT_BORDER or FOOTPRINT_SKIP).
struct SourceRun {
    Range xs;
    uchar outside;
};

//! Footprints of the destination pixels, one row at a time; thread-safe.
class FootprintSource {
public:
    virtual ~FootprintSource() {}
    //! Fills quads[x] and status[x] for x in `xs` of destination row y, in
    //! float or (for CV_64F sources) double.
    virtual void row(int y, Range xs, Quad_<float>* quads, uchar* status) const = 0;
    virtual void row(int y, Range xs, Quad_<double>* quads, uchar* status) const = 0;
    //! The ProjectiveRun of `xs` on row y; an empty one where not known.
    virtual ProjectiveRun projectiveRun(int /*y*/, Range xs) const {
        return ProjectiveRun{Range(xs.start, xs.start), glm::dmat3(1.0), false};
    }
    //! The SourceRun of `xs` on row y, known without projecting a footprint;
    //! all of xs where not known.
    virtual SourceRun nearSource(int /*y*/, Range xs) const { return SourceRun{xs, FOOTPRINT_FILTER}; }
    //! The pixels of xs on row y whose footprints hold at most one texel
    //! for certain, known without projecting them; an empty run where not known.
    virtual Range atMostOneTexel(int /*y*/, Range xs) const { return Range(xs.start, xs.start); }
    //! The destination-to-source map where it is affine and maps every pixel
    //! to its footprint (a warpAffine, or a homography whose last row is
    //! (0, 0, 1)); null where the footprints are not all one parallelogram.
    virtual const glm::dmat3* affineMap() const { return nullptr; }
};

//! Every pixel's footprint under the affine map `toSource` (an affineMap()),
//! about a centre at the origin: the images of the unit square's corners, at
//! a level of texel size `s` (levelScale).
template <typename R>
Quad_<R> affineFootprint(const glm::dmat3& toSource, double s = 1.0) {
    static const double kCorners[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
    const glm::dvec2 dx(toSource[0][0] * s, toSource[0][1] * s), dy(toSource[1][0] * s, toSource[1][1] * s);
    Quad_<R> q;
    q.centre = Vec2<R>(R(0));
    for (int i = 0; i < 4; ++i) q.p[i] = Vec2<R>(kCorners[i][0] * dx + kCorners[i][1] * dy);
    return q;
}

} // namespace mipwarp
} // namespace cv

#endif
