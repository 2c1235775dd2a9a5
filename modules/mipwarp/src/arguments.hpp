// Argument checks shared by the entry points (warpPerspective, warpAffine and
// any other that fills a destination from a Mipmap).
#ifndef MIPWARP_ARGUMENTS_HPP
#define MIPWARP_ARGUMENTS_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

//! Throws unless src is a non-empty 2-D CV_8U/16U/32F/64F image of 1 to 4
//! channels; the messages call it `name`.
void checkSource(InputArray src, const char* name = "src");
//! The interpolation part of `flags`, as INTER_NEAREST, INTER_LINEAR,
//! INTER_CUBIC or INTER_LANCZOS4; throws on an unknown one.
int interpolationOf(int flags);
//! Throws unless every member of params is in range.
void checkParams(const WarpParams& params);
//! Throws unless borderMode is one that mipwarp supports.
void checkBorder(int borderMode);
//! dst.create(dsize, type), throwing a message that names dsize where the
//! destination's bytes overflow size_t or cannot be allocated.
void createDestination(OutputArray dst, Size dsize, int type);

} // namespace mipwarp
} // namespace cv

#endif
