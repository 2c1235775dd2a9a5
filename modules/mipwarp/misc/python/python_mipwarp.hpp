// cv2.mipwarp only (OpenCV's build reads misc/python/python_*.hpp both as
// declarations to wrap and as code of cv2): the calls that take a Mipmap.
// cv2 holds an object of a CV_EXPORTS_W class by Ptr and can neither pass it
// as `const Mipmap&` nor return one by value (Mipmap has no public default
// constructor), so these take and return the Ptr. mipwarp's own library and
// its nanobind package do not use this file.
#ifndef OPENCV_MIPWARP_PYTHON_MIPWARP_HPP
#define OPENCV_MIPWARP_PYTHON_MIPWARP_HPP

#include "opencv2/mipwarp.hpp"

namespace cv {
namespace mipwarp {

/** @brief Mipmap::fromLevels: wraps a pyramid built elsewhere, level 0 first (see Mipmap::fromLevels).

cv2's name for a static method, as cv2.mipwarp.Mipmap_fromLevels.
*/
CV_EXPORTS_W inline Ptr<Mipmap> Mipmap_fromLevels(const std::vector<Mat>& levels) {
    return makePtr<Mipmap>(Mipmap::fromLevels(levels));
}

/** @brief warpPerspective of a Mipmap built once (see the overload taking an image). */
CV_EXPORTS_W inline void warpPerspective(const Ptr<Mipmap>& src, OutputArray dst, InputArray M, Size dsize,
                                         int flags = INTER_LINEAR, int borderMode = BORDER_CONSTANT,
                                         const Scalar& borderValue = Scalar(),
                                         const WarpParams& params = WarpParams()) {
    CV_Assert(src && "src must be an image or a Mipmap");
    warpPerspective(*src, dst, M, dsize, flags, borderMode, borderValue, params);
}

/** @brief warpAffine of a Mipmap built once (see the overload taking an image). */
CV_EXPORTS_W inline void warpAffine(const Ptr<Mipmap>& src, OutputArray dst, InputArray M, Size dsize,
                                    int flags = INTER_LINEAR, int borderMode = BORDER_CONSTANT,
                                    const Scalar& borderValue = Scalar(), const WarpParams& params = WarpParams()) {
    CV_Assert(src && "src must be an image or a Mipmap");
    warpAffine(*src, dst, M, dsize, flags, borderMode, borderValue, params);
}

/** @brief remap of a Mipmap built once (see the overload taking an image). */
CV_EXPORTS_W inline void remap(const Ptr<Mipmap>& src, OutputArray dst, InputArray map1, InputArray map2,
                               int interpolation, int borderMode = BORDER_CONSTANT,
                               const Scalar& borderValue = Scalar(), const WarpParams& params = WarpParams()) {
    CV_Assert(src && "src must be an image or a Mipmap");
    remap(*src, dst, map1, map2, interpolation, borderMode, borderValue, params);
}

} // namespace mipwarp
} // namespace cv

#endif
