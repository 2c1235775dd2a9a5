// WarpParams::linearLight around a warp: the source decoded to linear light
// (linear_light.cpp's tables), the unchanged warp run on it, its result
// encoded back. A working type around the kernels, not kernels of its own.
#ifndef MIPWARP_LINEAR_LIGHT_HPP
#define MIPWARP_LINEAR_LIGHT_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

//! Runs `warp(linear, linearDst, linearBorderValue)` on `src` decoded to
//! linear light and encodes linearDst back into `dst` (of size `dsize` and
//! src's type). Under BORDER_TRANSPARENT a `dst` of that size and type is
//! decoded first, so that the pixels the warp leaves come back as they were
//! (the round trip is exact, but for colour under alpha 0, which becomes 0).
template <class Warp>
void warpInLinearLight(const Mat& src, OutputArray dst, Size dsize, int borderMode, const Scalar& borderValue,
                       Warp&& warp) {
    Mat linear, linearDst;
    toLinearLight(src, linear);
    if (borderMode == BORDER_TRANSPARENT && dst.size() == dsize && dst.type() == src.type())
        toLinearLight(dst.getMat(), linearDst);
    warp(linear, linearDst, linearLightValue(borderValue, src.type()));
    fromLinearLight(linearDst, dst, src.type());
}

} // namespace mipwarp
} // namespace cv

#endif
