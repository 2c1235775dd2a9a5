// Where no footprint is filtered the warp's result is cv2's interpolation, so
// there the warp is OpenCV's own (the same code, the same cost): the whole
// call where every footprint holds at most a texel, or else first the
// rectangle of the destination that holds the magnified pixels, which the
// footprint filter then leaves as they are (FilterSetup::interpolated).
#ifndef MIPWARP_OPENCV_INTERPOLATION_HPP
#define MIPWARP_OPENCV_INTERPOLATION_HPP

#include "footprint_areas.hpp"

namespace cv {
namespace mipwarp {

class OpenCVInterpolation {
public:
    //! The part of a call that OpenCV's warp takes: `toSource` maps the
    //! destination to the source (a homography, or an affine map where
    //! `affine`), `areas` are its footprints' (the same map, w > 0 in front).
    OpenCVInterpolation(const Matx33d& toSource, bool affine, const FootprintAreas& areas, Size dsize, Size srcSize,
                        int type, int interpolation, int borderMode, const Scalar& borderValue, int filter);

    //! Every pixel of the destination is OpenCV's: the call needs no pyramid.
    //! (Not the same as a region of the destination's size: a region bounds
    //! rows of magnified pixels, and may hold minified ones between them.)
    bool whole() const { return part_.whole; }
    //! The destination's pixels that render() fills; empty for none.
    const Rect& region() const { return part_.region; }
    //! OpenCV's warp of `src` (level 0) into region() of `dst`.
    void render(const Mat& src, Mat& dst) const;

private:
    //! The destination's pixels OpenCV's warp takes, and whether those are all of them.
    struct Part {
        Rect region;
        bool whole;
    };
    Part partOf(const FootprintAreas& areas, int type, int interpolation, int filter, Size srcSize) const;

    Matx33d toSource_;
    bool affine_;
    Size dsize_;
    int interpolation_, borderMode_;
    Scalar borderValue_;
    Part part_; //!< after the members partOf reads
};

//! Whether OpenCV's INTER_LINEAR warp of the magnified pixels (the caller's,
//! setOpenCVWarp, or the linked OpenCV's) rounds coordinates to 1/32 texel
//! with 15-bit weights, as OpenCV 4.x does; 5.x interpolates in float.
bool openCVsLinearOnFixedPointGrid();

} // namespace mipwarp
} // namespace cv

#endif
