// The destination every warp fills (render.cpp, nearest.cpp): its allocation,
// and the scratch image that stands in for it where it shares memory with the
// source.
#ifndef MIPWARP_DESTINATION_HPP
#define MIPWARP_DESTINATION_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

//! dst.create(dsize, type), throwing a message that names dsize where the
//! destination's bytes overflow size_t or cannot be allocated. A destination
//! allocated here under BORDER_TRANSPARENT, whose pixels the warp may leave,
//! starts at 0 rather than at what the memory held before.
void createDestination(OutputArray dst, Size dsize, int type, int borderMode);
//! Whether two images share any memory.
inline bool sharesMemory(const Mat& a, const Mat& b) { return a.datastart < b.dataend && b.datastart < a.dataend; }
//! Calls render(target) with dst as the target, or, where dst shares memory
//! with src (dst may be src itself), with a scratch image that is copied into
//! dst after; under BORDER_TRANSPARENT the scratch starts as dst's copy.
template <class Render>
void renderApartFrom(const Mat& src, Mat& dst, int borderMode, Render&& render) {
    if (!sharesMemory(dst, src)) return render(dst);
    Mat aside = borderMode == BORDER_TRANSPARENT ? dst.clone() : Mat(dst.size(), dst.type());
    render(aside);
    aside.copyTo(dst);
}

} // namespace mipwarp
} // namespace cv

#endif
