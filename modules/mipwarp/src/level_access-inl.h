// Read access to the levels a call reads, each padded by the kernels' reach
// (padded_levels.hpp): rows and texels within the margin straight from the
// padded levels, with border extrapolation beyond it, row scans, and the test
// that a block may be read straight from the rows.
#include "border.hpp"
#include "padded_levels.hpp"
#include "weighted_sum-inl.h"

#include <vector>

#if defined(MIPWARP_LEVEL_ACCESS_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_LEVEL_ACCESS_INL_H
#undef MIPWARP_LEVEL_ACCESS_INL_H
#else
#define MIPWARP_LEVEL_ACCESS_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! Texels that must follow, inside the level, the last texel that a read
//! straight from the rows weighs: 8-bit loads reach past it by up to one (a
//! 3-channel texel read as a 4-byte word, two as 8 bytes). GaussianFilter's
//! blocks count the column after their groups as read (blockEnd).
constexpr int kReadMargin = 1;

template <typename T, int CN>
class Texture {
public:
    using WT = WorkType<T>;

    //! Levels 0 .. last of `pyramid` (all where -1), padded by `margin`
    //! (levelMargin), the border value saturated to T, as cv2 converts it.
    Texture(const Mipmap& pyramid, int borderMode, const Scalar& borderValue, int last = -1,
            int margin = kLevelMargin)
        : padded_(pyramid, last < 0 ? pyramid.levels() - 1 : last, margin, borderMode, borderValue),
          mode_(borderMode) {
        for (int k = 0; k < padded_.levels(); ++k) {
            origins_.push_back(padded_.level(k).data);
            steps_.push_back((ptrdiff_t)padded_.level(k).step[0]);
        }
        for (int c = 0; c < CN; ++c) border_[c] = (WT)saturate_cast<T>(borderValue[c]);
        const T* topTexel = pyramid.level(pyramid.levels() - 1).template ptr<T>(0);
        for (int c = 0; c < CN; ++c) mean_[c] = (WT)topTexel[c];
    }

    //! The last level the call reads.
    int top() const { return padded_.levels() - 1; }
    //! Level k's own texels (its size; its rows reach margin() texels further, row()).
    const Mat& level(int k) const { return padded_.level(k); }
    //! The texels by which every level is padded on each side.
    int margin() const { return padded_.margin(); }
    //! Row j of level k: texel i at row(k, j) + i * CN, for i and j within
    //! margin() of the level, negative ones included.
    const T* row(int k, int j) const { return (const T*)(origins_[k] + j * steps_[k]); }

    //! True when texels [i0, i1 + kReadMargin] x [j0, j1] lie inside level k
    //! or its margin: the block can be read straight from the rows (row()).
    bool readable(int k, int i0, int i1, int j0, int j1) const {
        const Mat& m = level(k);
        const int pad = margin();
        return i0 >= -pad && j0 >= -pad && i1 + kReadMargin < m.cols + pad && j1 < m.rows + pad;
    }
    int borderMode() const { return mode_; }
    const WT* borderValue() const { return border_; }
    //! The mean of the whole image: the top level's single texel.
    const WT* mean() const { return mean_; }

    //! Texel (i, j) of level k after border extrapolation: from the margin,
    //! and beyond it the level's own texel that borderIndex gives; nullptr
    //! for the constant border there.
    const T* texel(int k, int i, int j) const {
        const Mat& m = level(k);
        const int pad = margin();
        if (i >= -pad && j >= -pad && i < m.cols + pad && j < m.rows + pad) return row(k, j) + i * CN;
        const int ii = borderIndex(i, m.cols, mode_), jj = borderIndex(j, m.rows, mode_);
        if (ii < 0 || jj < 0) return nullptr;
        return row(k, jj) + ii * CN;
    }

    //! An empty sum relative to texel (i, j) of level k (or the border value
    //! there), for a sum around it: kRelativeSums.
    Accumulator<T, CN> accumulatorAt(int k, int i, int j) const {
        Accumulator<T, CN> acc;
        acc.relativeTo(texel(k, i, j), border_);
        return acc;
    }

    //! Calls visit(i, texel) for i = i0, i0 + stride, ... <= i1 on row j of level k,
    //! reading straight from the row where the span lies inside the level or its margin.
    template <class Visit>
    void scanRow(int k, int j, int i0, int i1, int stride, Visit&& visit) const {
        const Mat& m = level(k);
        const int pad = margin();
        if (j >= -pad && j < m.rows + pad && i0 >= -pad && i1 < m.cols + pad) {
            const T* texels = row(k, j);
            for (int i = i0; i <= i1; i += stride) visit(i, texels + i * CN);
        } else {
            for (int i = i0; i <= i1; i += stride) visit(i, texel(k, i, j));
        }
    }

private:
    PaddedLevels padded_;
    std::vector<const uchar*> origins_; //!< each level's texel (0, 0)
    std::vector<ptrdiff_t> steps_;      //!< and its bytes per row
    int mode_;
    WT border_[CN];
    WT mean_[CN];
};

MIPWARP_SIMD_END

#endif
