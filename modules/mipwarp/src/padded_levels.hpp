// The levels a call reads, each padded once per call by the kernels' reach,
// so that a footprint reaching past the source's edge is read straight from
// the rows, as one inside is (OpenCV's remap likewise reads its border pixels
// from tables). A margin texel of level k, and the partial last column or row
// of a level whose size is no multiple of 2^k, is the mean of the
// border-extended level-0 image over the level-0 pixels it covers (texel j
// covers [j 2^k, (j+1) 2^k), Williams 1983): the level of the extended image,
// which the level's own texels extended are not where its last one is
// partial, so that odd and even sizes filter alike. BORDER_TRANSPARENT keeps
// the level's own edge texels, clamped, as borderIndex gives them.
#ifndef MIPWARP_PADDED_LEVELS_HPP
#define MIPWARP_PADDED_LEVELS_HPP

#include "precomp.hpp"

#include <glm/mat3x3.hpp>

#include <vector>

namespace cv {
namespace mipwarp {

//! The texels by which each level is padded on every side: a footprint
//! centred inside a level reads at most half its box (the area rule's box,
//! about 6 texels at the default budget, EWA's disc of 4 M texels about 7)
//! and the tent's texel past it, and the block kernels' last group past that
//! (kBlockLanes, 8 on AVX2 and AVX3) with its 4-byte load (kReadMargin).
//! Texels beyond it are read through borderIndex.
constexpr int kLevelMargin = 20;

//! The largest image (in pixels) whose levels a call pads (levelMargin), its
//! coarser levels' margins made from the image itself, the extended image's
//! levels (odd and even sizes alike). A larger one's levels are read as they
//! are, texels past the edge through borderIndex: the padded copies of a
//! 4096^2 texture's levels (a ground plane reads every level) and the sums'
//! pass over it in double precision cost 0.3 s a call, more than its warp
//! (trilinear's 26 ms). Augmentation's images and most photos lie below it.
constexpr size_t kExactEdgePixels = size_t(1) << 21;

//! The most a call's padded level 0 holds, in units of the texels of its
//! source and destination together (levelMargin): a padded texel costs a
//! copy, a filtered pixel reads tens of texels (the tables' 36 at a 2x
//! shrink), so a margin within it costs a fraction of the warp it speeds up.
//! Augmentation's rotated shrinks pad all the way, while a 40000 x 1 source
//! under a destination reaching 40000 texels past it pads a few texels more,
//! not 10^10 (found by the fuzzer).
constexpr double kPaddedShare = 16.0;

//! The margin of a call's levels 0 .. last: kLevelMargin, and under the
//! modes that extend the image (REPLICATE, REFLECT, REFLECT_101, WRAP) with a
//! map `toSource` (destination to level 0, affine or projective: a
//! FootprintSource::pointMap; null for none) that reads level 0 alone, as
//! far again as the destination's corners reach past the source (the image
//! of the destination's rectangle, where w > 0 at its corners, is the convex
//! quad of theirs), at most its larger side and within kPaddedShare: a
//! footprint past the edge is then read from the rows as one inside is,
//! rather than texel by texel through borderIndex (augmentation's shrinks
//! and mild perspectives, which the default filters on level 0, put up to a
//! side's worth of the destination past the source). A coarser
//! level's margin is made texel by texel from the image (EdgeLevel), at a
//! cost that would outweigh what it saves.
int levelMargin(const glm::dmat3* toSource, Size srcSize, Size dsize, int borderMode, int last);
//! (0, no padding, for a source past kExactEdgePixels.)

class PaddedLevels {
public:
    //! Levels 0 .. last of `pyramid`, each padded by `margin` texels under
    //! `borderMode` (BORDER_CONSTANT's margin holds borderValue saturated to
    //! the pyramid's type, as cv2 converts it).
    PaddedLevels(const Mipmap& pyramid, int last, int margin, int borderMode, const Scalar& borderValue);

    int margin() const { return margin_; }
    int levels() const { return (int)inside_.size(); }
    //! Level k's own texels: a view into its padded image, whose rows reach
    //! margin() texels to either side and which has margin() rows above and below.
    const Mat& level(int k) const { return inside_[k]; }

private:
    std::vector<Mat> inside_;
    int margin_;
};

} // namespace mipwarp
} // namespace cv

#endif
