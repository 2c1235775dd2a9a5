// The raw layer under the entry points: footprints come from a FootprintSource
// (a homography here; remap's maps could be another), the driver dispatches on
// type, channels and filter once and runs parallel_for_ over rows.
#ifndef MIPWARP_WARP_DRIVER_HPP
#define MIPWARP_WARP_DRIVER_HPP

#include "footprint.hpp"

namespace cv {
namespace mipwarp {

//! What to do with one destination pixel, decided with its footprint.
enum FootprintStatus : uchar {
    FOOTPRINT_FILTER = 0, //!< filter the quad
    FOOTPRINT_SKIP,       //!< leave the pixel untouched (BORDER_TRANSPARENT)
    FOOTPRINT_BORDER,     //!< write the border value (BORDER_CONSTANT)
    FOOTPRINT_MEAN        //!< unbounded footprint under a periodic or extending border: the image's mean
};

//! Footprints of the destination pixels, one row at a time; thread-safe.
class FootprintSource {
public:
    virtual ~FootprintSource() {}
    //! Fills quads[x] and status[x] for x in `xs` of destination row y, in
    //! float or (for CV_64F sources) double.
    virtual void row(int y, Range xs, Quad_<float>* quads, uchar* status) const = 0;
    virtual void row(int y, Range xs, Quad_<double>* quads, uchar* status) const = 0;
    //! The run of `xs` on row y whose footprints lie inside the source: each
    //! status there is FOOTPRINT_FILTER and no footprint moves by a period, so
    //! a row kernel may take the run without quads. Empty where not known.
    virtual Range interior(int /*y*/, Range xs) const { return Range(xs.start, xs.start); }
    //! The destination-to-source homography behind the footprints, or nullptr.
    virtual const Matx33d* homography() const { return nullptr; }
};

//! The source of a call, a pyramid or an image: its image, and its pyramid
//! (built only where a filter needs one).
inline const Mat& levelZero(const Mipmap& src) { return src.level(0); }
inline const Mat& levelZero(const Mat& src) { return src; }
inline const Mipmap& pyramidOf(const Mipmap& src) { return src; }
inline Mipmap pyramidOf(const Mat& src) { return Mipmap(src); }

//! Creates `dst` of size `dsize` and the pyramid's type and fills it from
//! `pyramid` through `footprints`. A `dst` that shares memory with the source
//! (level 0) is rendered aside and copied, so dst may be src itself.
void renderWarp(const Mipmap& pyramid, const FootprintSource& footprints, OutputArray dst, Size dsize,
                int interpolation, int borderMode, const Scalar& borderValue, const WarpParams& params);

} // namespace mipwarp
} // namespace cv

#endif
