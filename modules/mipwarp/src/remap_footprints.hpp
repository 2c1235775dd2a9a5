// Footprints read off remap's maps: each pixel's corners interpolated from the
// map entries around them, with seams, invalid entries and the map's edges
// bridged by one-sided differences.
#ifndef MIPWARP_REMAP_FOOTPRINTS_HPP
#define MIPWARP_REMAP_FOOTPRINTS_HPP

#include "footprint_classifier.hpp"

namespace cv {
namespace mipwarp {

class RemapFootprints : public FootprintSource {
public:
    //! `map` is CV_32FC2 and holds the source point of every destination pixel.
    RemapFootprints(const Mat& map, Size srcSize, int borderMode) : map_(map), classifier_(srcSize, borderMode) {}

    void row(int y, Range xs, Quad_<float>* quads, uchar* status) const override { rows(y, xs, quads, status); }
    void row(int y, Range xs, Quad_<double>* quads, uchar* status) const override { rows(y, xs, quads, status); }

private:
    template <typename R>
    void rows(int y, Range xs, Quad_<R>* quads, uchar* status) const;
    //! Pixel (x, y)'s centre and corners read off the map; false where its entry is not known.
    bool footprint(int y, int x, glm::dvec2& centre, glm::dvec2* corners) const;

    Mat map_;
    FootprintClassifier classifier_;
};

} // namespace mipwarp
} // namespace cv

#endif
