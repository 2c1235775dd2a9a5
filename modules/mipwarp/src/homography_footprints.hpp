// Footprints under a homography: each pixel's corners and centre mapped
// through the destination-to-source matrix, a row at a time.
#ifndef MIPWARP_HOMOGRAPHY_FOOTPRINTS_HPP
#define MIPWARP_HOMOGRAPHY_FOOTPRINTS_HPP

#include "footprint_areas.hpp"
#include "footprint_classifier.hpp"

#include <glm/gtc/type_ptr.hpp>

namespace cv {
namespace mipwarp {

class HomographyFootprints : public FootprintSource {
public:
    //! `toSource` (the entry's matrix, row-major) maps destination to source
    //! with w > 0 in front of the camera.
    HomographyFootprints(const Matx33d& toSource, Size srcSize, int borderMode)
        : H_(glm::transpose(glm::make_mat3(toSource.val))), areas_(H_), classifier_(srcSize, borderMode) {}

    void row(int y, Range xs, Quad_<float>* quads, uchar* status) const override { rows(y, xs, quads, status); }
    void row(int y, Range xs, Quad_<double>* quads, uchar* status) const override { rows(y, xs, quads, status); }
    ProjectiveRun projectiveRun(int y, Range xs) const override { return ProjectiveRun{interior(y, xs), H_}; }
    Range atMostOneTexel(int y, Range xs) const override { return areas_.atMostOneTexel(y, xs); }
    const glm::dmat3* affineMap() const override {
        return H_[0].z == 0 && H_[1].z == 0 && H_[2].z == 1 ? &H_ : nullptr;
    }
    const glm::dmat3* pointMap() const override { return &H_; }
    SourceRun nearSource(int y, Range xs) const override;
    const FootprintAreas& areas() const { return areas_; }

private:
    template <typename R>
    void rows(int y, Range xs, Quad_<R>* quads, uchar* status) const;
    //! The pixels of xs on row y whose footprints lie in the classifier's interior box.
    Range interior(int y, Range xs) const;

    //! H (X, Y, 1), the homogeneous source point of destination point (X, Y).
    glm::dvec3 project(double X, double Y) const { return H_ * glm::dvec3(X, Y, 1.0); }

    glm::dmat3 H_;
    FootprintAreas areas_;
    FootprintClassifier classifier_;
};

} // namespace mipwarp
} // namespace cv

#endif
