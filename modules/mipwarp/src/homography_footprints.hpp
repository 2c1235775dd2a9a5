// Footprints under a homography: each pixel's corners and centre mapped
// through the destination-to-source matrix, evaluated incrementally along a row.
#ifndef MIPWARP_HOMOGRAPHY_FOOTPRINTS_HPP
#define MIPWARP_HOMOGRAPHY_FOOTPRINTS_HPP

#include "footprint_status.hpp"

namespace cv {
namespace mipwarp {

class HomographyFootprints : public FootprintSource {
public:
    //! `toSource` maps destination to source with w > 0 in front of the camera.
    HomographyFootprints(const Matx33d& toSource, Size srcSize, int borderMode)
        : H_(toSource), classifier_(srcSize, borderMode) {}

    void row(int y, Range xs, Quad_<float>* quads, uchar* status) const override { rows(y, xs, quads, status); }
    void row(int y, Range xs, Quad_<double>* quads, uchar* status) const override { rows(y, xs, quads, status); }
    Range interior(int y, Range xs) const override;
    const Matx33d* homography() const override { return &H_; }

private:
    template <typename R>
    void rows(int y, Range xs, Quad_<R>* quads, uchar* status) const;

    //! H (X, Y, 1), the homogeneous source point of destination point (X, Y).
    glm::dvec3 project(double X, double Y) const {
        return glm::dvec3(H_(0, 0) * X + H_(0, 1) * Y + H_(0, 2), H_(1, 0) * X + H_(1, 1) * Y + H_(1, 2),
                          H_(2, 0) * X + H_(2, 1) * Y + H_(2, 2));
    }

    Matx33d H_;
    FootprintClassifier classifier_;
};

} // namespace mipwarp
} // namespace cv

#endif
