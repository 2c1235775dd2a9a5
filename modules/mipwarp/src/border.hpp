// Border extrapolation of texel indices, applied alike at every pyramid level.
#ifndef MIPWARP_BORDER_HPP
#define MIPWARP_BORDER_HPP

namespace cv {
namespace mipwarp {

//! borderIndex for an `i` outside [0, n): the modes, kept out of line so that
//! the inside test stays a compare in every scan.
int borderIndexOutside(int i, int n, int mode);

//! Index of the texel that stands at `i` on an axis of `n` texels, or -1 where
//! BORDER_CONSTANT puts the border value. Any distance works (a plane tiled by
//! BORDER_WRAP is periodic over any number of periods). BORDER_TRANSPARENT
//! clamps: its untouched pixels are decided by the footprint centre, and the
//! texels that a footprint straddling the edge reads are the nearest ones.
inline int borderIndex(int i, int n, int mode) {
    if ((unsigned)i < (unsigned)n) return i;
    return borderIndexOutside(i, n, mode);
}

} // namespace mipwarp
} // namespace cv

#endif
