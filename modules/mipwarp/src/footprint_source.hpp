// The footprints' interface: what the kernels read of the destination pixels'
// footprints, whatever produces them (a homography, remap's maps).
#ifndef MIPWARP_FOOTPRINT_SOURCE_HPP
#define MIPWARP_FOOTPRINT_SOURCE_HPP

#include "quad.hpp"

#include <algorithm>
#include <cmath>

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
    //! The destination-to-source map where one matrix maps every pixel's
    //! centre and corners (the footprints' map: w > 0 in front of the
    //! camera), affine or projective; null where the footprints come from
    //! elsewhere (remap's maps).
    virtual const glm::dmat3* pointMap() const { return nullptr; }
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

//! A footprint at least as large as that of every pixel of a destination
//! of `dsize` under the projective map `H` (a pointMap()), for the levels a
//! call reads (lastLevelRead): a square about the origin whose side bounds
//! both sides of each pixel's bounding box and the Frobenius norm of its
//! Jacobian, so its area the pixel's area and its axes the pixel's ellipse,
//! grown by `slack`; false where w is not positive over the destination
//! (its horizon in view), whose footprints have no bound. Each pixel's quad
//! is the image of its unit square, whose sides are the partial derivatives
//! of (u, v) = (U, V) / w at points of the square: du/dx = ((h11 h32 - h12
//! h31) y + h11 h33 - h13 h31) / w^2, affine in y over w^2, and likewise the
//! others, so each is at most its numerator's largest magnitude at the
//! rectangle's corners over the least w there, w being affine.
template <typename R>
bool largestFootprint(const glm::dmat3& H, Size dsize, double slack, Quad_<R>& q) {
    // The pixels' squares: [-1/2, W - 1/2] x [-1/2, H - 1/2].
    const double x0 = -0.5, x1 = dsize.width - 0.5, y0 = -0.5, y1 = dsize.height - 0.5;
    // glm is column-major: H[column][row], so h_rc = H[c - 1][r - 1].
    const auto h = [&](int r, int c) { return H[c - 1][r - 1]; };
    double wMin = HUGE_VAL;
    for (const double x : {x0, x1})
        for (const double y : {y0, y1}) wMin = std::min(wMin, h(3, 1) * x + h(3, 2) * y + h(3, 3));
    if (!(wMin > 0)) return false;
    //! max |a t + b| over t in [t0, t1], over w_min^2.
    const auto bound = [&](double a, double b, double t0, double t1) {
        return std::max(std::abs(a * t0 + b), std::abs(a * t1 + b)) / (wMin * wMin);
    };
    double sides[2], squares = 0;
    for (int r = 1; r <= 2; ++r) { // u, then v
        const double dx = bound(h(r, 1) * h(3, 2) - h(r, 2) * h(3, 1), h(r, 1) * h(3, 3) - h(r, 3) * h(3, 1), y0, y1);
        const double dy = bound(h(r, 2) * h(3, 1) - h(r, 1) * h(3, 2), h(r, 2) * h(3, 3) - h(r, 3) * h(3, 2), x0, x1);
        sides[r - 1] = dx + dy;
        squares += dx * dx + dy * dy;
    }
    const double half = 0.5 * slack * std::max({sides[0], sides[1], std::sqrt(squares)});
    if (!std::isfinite(half)) return false;
    q.centre = Vec2<R>(R(0));
    q.p[0] = Vec2<R>(R(-half), R(-half));
    q.p[1] = Vec2<R>(R(half), R(-half));
    q.p[2] = Vec2<R>(R(half), R(half));
    q.p[3] = Vec2<R>(R(-half), R(half));
    return true;
}

} // namespace mipwarp
} // namespace cv

#endif
