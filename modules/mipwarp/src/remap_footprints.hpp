// Footprints read off remap's maps: each pixel's corners interpolated from the
// map entries around them, with seams, invalid entries and the map's edges
// bridged by one-sided differences.
#ifndef MIPWARP_REMAP_FOOTPRINTS_HPP
#define MIPWARP_REMAP_FOOTPRINTS_HPP

#include "footprint_status.hpp"

namespace cv {
namespace mipwarp {

class RemapFootprints : public FootprintSource {
public:
    //! `map` is CV_32FC2 and holds the source point of every destination pixel.
    RemapFootprints(const Mat& map, Size srcSize, int borderMode) : map_(map), classifier_(srcSize, borderMode) {}

    void row(int y, Range xs, Quad* quads, uchar* status) const override;

private:
    Mat map_;
    FootprintClassifier classifier_;
};

} // namespace mipwarp
} // namespace cv

#endif
