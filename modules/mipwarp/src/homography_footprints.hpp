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

    void row(int y, int width, Quad* quads, uchar* status) const override;

private:
    Matx33d H_;
    FootprintClassifier classifier_;
};

} // namespace mipwarp
} // namespace cv

#endif
