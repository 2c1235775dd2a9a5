// Read access to the pyramid's levels: texels with border extrapolation at
// any level, row scans, and the test that a block may be read straight from
// the rows.
#include "border.hpp"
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

    //! The border value saturated to T, as cv2 converts it.
    Texture(const Mipmap& pyramid, int borderMode, const Scalar& borderValue) : mode_(borderMode) {
        for (int k = 0; k < pyramid.levels(); ++k) levels_.push_back(pyramid.level(k));
        for (int c = 0; c < CN; ++c) border_[c] = (WT)saturate_cast<T>(borderValue[c]);
        const T* topTexel = levels_.back().template ptr<T>(0);
        for (int c = 0; c < CN; ++c) mean_[c] = (WT)topTexel[c];
    }

    int top() const { return (int)levels_.size() - 1; }
    //! Level k of the pyramid, for the kernels that read its rows themselves.
    const Mat& level(int k) const { return levels_[k]; }
    //! Row j of level k, texel i at row(k, j) + i * CN, where readable() says so.
    const T* row(int k, int j) const { return levels_[k].template ptr<T>(j); }

    //! True when texels [i0, i1 + kReadMargin] x [j0, j1] lie inside level k:
    //! the block can be read straight from the rows, without border extrapolation.
    bool readable(int k, int i0, int i1, int j0, int j1) const {
        const Mat& m = levels_[k];
        return i0 >= 0 && j0 >= 0 && i1 + kReadMargin < m.cols && j1 < m.rows;
    }
    int borderMode() const { return mode_; }
    const WT* borderValue() const { return border_; }
    //! The mean of the whole image: the top level's single texel.
    const WT* mean() const { return mean_; }

    //! Texel (i, j) of level k after border extrapolation; nullptr for the constant border.
    const T* texel(int k, int i, int j) const {
        const Mat& m = levels_[k];
        const int ii = borderIndex(i, m.cols, mode_), jj = borderIndex(j, m.rows, mode_);
        if (ii < 0 || jj < 0) return nullptr;
        return m.template ptr<T>(jj) + ii * CN;
    }

    //! An empty sum relative to texel (i, j) of level k (or the border value
    //! there), for a sum around it: kRelativeSums.
    Accumulator<T, CN> accumulatorAt(int k, int i, int j) const {
        Accumulator<T, CN> acc;
        acc.relativeTo(texel(k, i, j), border_);
        return acc;
    }

    //! Calls visit(i, texel) for i = i0, i0 + stride, ... <= i1 on row j of level k,
    //! reading straight from the row where the span lies inside the image.
    template <class Visit>
    void scanRow(int k, int j, int i0, int i1, int stride, Visit&& visit) const {
        const Mat& m = levels_[k];
        const int jj = borderIndex(j, m.rows, mode_);
        if (jj < 0) {
            for (int i = i0; i <= i1; i += stride) visit(i, (const T*)nullptr);
            return;
        }
        const T* row = m.template ptr<T>(jj);
        if (i0 >= 0 && i1 < m.cols) {
            for (int i = i0; i <= i1; i += stride) visit(i, row + i * CN);
        } else {
            for (int i = i0; i <= i1; i += stride) {
                const int ii = borderIndex(i, m.cols, mode_);
                visit(i, ii < 0 ? (const T*)nullptr : row + ii * CN);
            }
        }
    }

private:
    std::vector<Mat> levels_;
    int mode_;
    WT border_[CN];
    WT mean_[CN];
};

MIPWARP_SIMD_END

#endif
