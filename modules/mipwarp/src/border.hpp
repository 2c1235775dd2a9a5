// Border extrapolation of texel indices, applied alike at every pyramid level.
#ifndef MIPWARP_BORDER_HPP
#define MIPWARP_BORDER_HPP

namespace cv {
namespace mipwarp {

//! Index of the texel that stands at `i` on an axis of `n` texels, or -1 where
//! BORDER_CONSTANT puts the border value. Any distance works (a plane tiled by
//! BORDER_WRAP is periodic over any number of periods). BORDER_TRANSPARENT
//! clamps: its untouched pixels are decided by the footprint centre, and the
//! texels that a footprint straddling the edge reads are the nearest ones.
inline int borderIndex(int i, int n, int mode) {
    if ((unsigned)i < (unsigned)n) return i;
    switch (mode) {
    case BORDER_CONSTANT: return -1;
    case BORDER_WRAP: {
        const int r = i % n;
        return r < 0 ? r + n : r;
    }
    case BORDER_REFLECT: { // fedcba|abcdefgh|hgfedcb
        const int period = 2 * n;
        int r = i % period;
        if (r < 0) r += period;
        return r < n ? r : period - 1 - r;
    }
    case BORDER_REFLECT_101: { // gfedcb|abcdefgh|gfedcba
        if (n == 1) return 0;
        const int period = 2 * n - 2;
        int r = i % period;
        if (r < 0) r += period;
        return r < n ? r : period - r;
    }
    default: // BORDER_REPLICATE, BORDER_TRANSPARENT
        return i < 0 ? 0 : n - 1;
    }
}

} // namespace mipwarp
} // namespace cv

#endif
