// INTER_NEAREST as cv2 computes it: every destination pixel copies the source
// pixel that cv::warpPerspective, cv::warpAffine or cv::remap of OpenCV 5.1
// picks, with their coordinate arithmetic to the bit (docs/cv2_parity.md). Never
// filtered and never blended, so a label map stays a label map.
#ifndef MIPWARP_NEAREST_HPP
#define MIPWARP_NEAREST_HPP

#include "precomp.hpp"

#include <memory>

namespace cv {
namespace mipwarp {

//! The source pixel that each destination pixel reads, a row at a time; thread-safe.
class NearestPoints {
public:
    virtual ~NearestPoints() {}
    //! ix[x] and iy[x] for the pixels x in [0, width) of destination row y:
    //! integer source coordinates, which the border mode places where they
    //! fall outside the source.
    virtual void row(int y, int width, int* ix, int* iy) const = 0;
};

//! cv::warpPerspective's points under the destination-to-source matrix it
//! warps with (M inverted, or M under WARP_INVERSE_MAP), for a `type` source
//! and a `dsize` destination.
std::unique_ptr<NearestPoints> perspectivePoints(const Matx33d& toSource, int type, Size dsize);
//! cv::warpAffine's points: rows 0 and 1 of `toSource`.
std::unique_ptr<NearestPoints> affinePoints(const Matx33d& toSource, int type);
//! cv::remap's points for its maps: a CV_32FC1 pair, CV_32FC2, or CV_16SC2
//! with or without the CV_16UC1 subpixel index.
std::unique_ptr<NearestPoints> remapPoints(const Mat& map1, const Mat& map2, int type);

//! Creates dst (dsize, the source's type) and copies into it the source pixel
//! at each point, extrapolated by borderMode (BORDER_ISOLATED removed) as
//! cv2 extrapolates it; `borderValue` fills channel c with borderValue[c % 4].
void renderNearest(const Mat& src, const NearestPoints& points, OutputArray dst, Size dsize, int borderMode,
                   const Scalar& borderValue);

} // namespace mipwarp
} // namespace cv

#endif
