// Argument checks shared by the entry points (warpPerspective, warpAffine,
// remap and the Mipmap constructors); the kernels below trust what passes them.
#ifndef MIPWARP_ARGUMENTS_HPP
#define MIPWARP_ARGUMENTS_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

//! Throws unless src is a non-empty 2-D CV_8U/16U/16S/32F/64F image of 1 to
//! CV_CN_MAX channels, or, for a warp whose `flags` are INTER_NEAREST, a CV_8S
//! or CV_32S one too (a label map: cv2 copies those, and filters none); a
//! negative `flags` is a pyramid's source. The messages call it `name`.
void checkSource(InputArray src, const char* name = "src", int flags = -1);
//! checkSource(src) for a warp under `flags`, then src as a Mat.
inline Mat checkedSource(InputArray src, int flags) {
    checkSource(src, "src", flags);
    return src.getMat();
}
//! The interpolation part of `flags`, as INTER_NEAREST, INTER_LINEAR,
//! INTER_CUBIC or INTER_LANCZOS4; throws on an unknown one.
int interpolationOf(int flags);
//! Throws unless every member of params is in range.
void checkParams(const WarpParams& params);
//! Throws if params.linearLight asks to decode a source of `srcType` that
//! holds no sRGB codes (any depth but CV_8U and CV_16U).
void checkLinearLight(const WarpParams& params, int srcType);
//! The border mode without BORDER_ISOLATED (a warp never reads outside the
//! source, ROI or not); throws unless the rest is one that mipwarp supports.
int borderModeOf(int borderMode);
} // namespace mipwarp
} // namespace cv

#endif
