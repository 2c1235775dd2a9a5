// The MIPmap pyramid (Williams 1983): each level is a 2x2 box reduction of the
// one below, with sizes rounded up. A texel of level k+1 is the exact mean of
// the level-0 pixels it covers: at an odd size the last child covers less of
// the image than the others, so children are weighted by the level-0 area they
// cover. The top level (1x1) is then exactly the mean of the image, which is
// what an ever larger footprint must converge to. A NaN child is left out of
// its parent's mean, the others' weights renormalised (valid_mean.hpp), so
// that a NaN hole stays on the levels it is whole in. The plain means are the
// kernels' build's (pyramid_reduce-inl.h), the odd edges are here.
#include "arguments.hpp"
#include "kernel_builds.hpp"
#include "pyramid_shape.hpp"
#include "valid_mean.hpp"

#include <vector>

namespace cv {
namespace mipwarp {
namespace {

// Level-0 pixels covered by texel `j` of a level whose texels span `span`
// level-0 pixels, in an image `full` pixels long.
inline int coverage(int j, int span, int full) { return std::min(span, full - j * span); }

// Texels of a level, along one axis of `n` children, whose two children both
// exist and cover equal areas: all but the last where n is odd, or where n is
// even but the last child is cut short by the image's end.
inline int evenParents(int n, int span, int full) {
    return (n % 2 == 0 && coverage(n - 1, span, full) < span) ? n / 2 - 1 : n / 2;
}

// A texel at an odd edge: children weighted by the level-0 area they cover,
// as the first child plus the weighted mean of the others' differences from
// it, so that equal children give exactly their value in any precision; over
// the children that are not NaN where that comes out NaN.
template <typename T>
void weightedTexel(const Mat& src, Mat& dst, int x, int y, int span, Size full) {
    const int cn = src.channels();
    const int x0 = 2 * x, x1 = std::min(2 * x + 1, src.cols - 1);
    const int y0 = 2 * y, y1 = std::min(2 * y + 1, src.rows - 1);
    const double wx0 = coverage(x0, span, full.width), wx1 = x1 != x0 ? coverage(x1, span, full.width) : 0.0;
    const double wy0 = coverage(y0, span, full.height), wy1 = y1 != y0 ? coverage(y1, span, full.height) : 0.0;
    const double norm = 1.0 / ((wx0 + wx1) * (wy0 + wy1));
    const T* s0 = src.ptr<T>(y0);
    const T* s1 = src.ptr<T>(y1);
    T* out = dst.ptr<T>(y) + x * cn;
    for (int c = 0; c < cn; ++c) {
        const double first = s0[x0 * cn + c];
        const double sum = wy0 * wx1 * (s0[x1 * cn + c] - first) +
                           wy1 * (wx0 * (s1[x0 * cn + c] - first) + wx1 * (s1[x1 * cn + c] - first));
        out[c] = saturate_cast<T>(first + sum * norm);
        if constexpr (std::is_floating_point<T>::value) {
            if (std::isnan(out[c])) {
                const double t[] = {first, (double)s0[x1 * cn + c], (double)s1[x0 * cn + c], (double)s1[x1 * cn + c]};
                const double w[] = {wy0 * wx0, wy0 * wx1, wy1 * wx0, wy1 * wx1};
                out[c] = (T)meanOfValid(t, w, 4);
            }
        }
    }
}

// The levels built in one pass over bands of the source's rows: each row of
// level k, once made, makes the row of level k + 1 that it completes, while
// its children are still in cache, so that the source is read once and no
// level is read back from memory. A band of 2^kBandLevels source rows makes
// whole rows of the levels up to kBandLevels, independently of the other
// bands (parallel_for_); the small levels above are made from the last one.
// Each texel is computed alike whatever the band or thread.
constexpr int kBandLevels = 5;

template <typename T>
class LevelRows {
public:
    LevelRows(std::vector<Mat>& levels, Size full, ReduceRow reduce) : levels_(levels), full_(full), reduce_(reduce) {
        for (size_t k = 1; k < levels.size(); ++k) {
            const Mat& below = levels[k - 1];
            const int span = 1 << (k - 1);
            evenRows_[k - 1] = evenParents(below.rows, span, full.height);
            evenCols_[k - 1] = evenRows_[k - 1] > 0 ? evenParents(below.cols, span, full.width) : 0;
        }
    }

    //! Row y of level k is complete: makes the rows above it that it
    //! completes, up to level `last`.
    void rowDone(int k, int y, int last) const {
        for (; k < last; ++k, y /= 2) {
            if (y % 2 == 0 && y + 1 < levels_[k].rows) return; // its pair is still to come
            makeRow(k + 1, y / 2);
        }
    }

private:
    //! Row y of level k from level k - 1: the plain means by the kernels'
    //! build, the odd edges weighted by area.
    void makeRow(int k, int y) const {
        const Mat& below = levels_[k - 1];
        Mat& level = levels_[k];
        const int evenCols = y < evenRows_[k - 1] ? evenCols_[k - 1] : 0;
        if (evenCols > 0) reduce_(level.type(), below.ptr(2 * y), below.ptr(2 * y + 1), level.ptr(y), evenCols);
        for (int x = evenCols; x < level.cols; ++x) weightedTexel<T>(below, level, x, y, 1 << (k - 1), full_);
    }

    std::vector<Mat>& levels_;
    Size full_;
    ReduceRow reduce_;
    //! Of level k + 1 at k: parents whose four children cover equal areas
    //! (an int's sides make at most 32 levels).
    int evenRows_[32], evenCols_[32];
};

template <typename T>
void buildLevels(std::vector<Mat>& levels, Size full, ReduceRow reduce) {
    const LevelRows<T> rows(levels, full, reduce);
    const int top = (int)levels.size() - 1;
    const int banded = std::min(top, kBandLevels);
    const int bandRows = 1 << banded;
    const int bands = (levels[0].rows + bandRows - 1) / bandRows;
    const auto band = [&](const Range& r) {
        for (int y = r.start * bandRows; y < std::min(r.end * bandRows, levels[0].rows); ++y) rows.rowDone(0, y, banded);
    };
    // parallel_for_'s own cost is a third of a small image's pyramid.
    if (bands > 1) parallel_for_(Range(0, bands), band);
    else band(Range(0, 1));
    for (int y = 0; y < levels[banded].rows; ++y) rows.rowDone(banded, y, top);
}

} // namespace

Mipmap::Mipmap(InputArray src) {
    checkSource(src, "Mipmap: src");
    const Size full = src.size();
    levels_.reserve(pyramidLevels(full));
    levels_.push_back(src.getMat());
    while (levels_.back().cols > 1 || levels_.back().rows > 1) {
        const Mat& below = levels_.back();
        levels_.push_back(Mat((below.rows + 1) / 2, (below.cols + 1) / 2, below.type()));
    }
    const ReduceRow reduce = chooseKernels().reduceRow;
    switch (levels_[0].depth()) {
    case CV_8U: buildLevels<uchar>(levels_, full, reduce); break;
    case CV_16U: buildLevels<ushort>(levels_, full, reduce); break;
    case CV_16S: buildLevels<short>(levels_, full, reduce); break;
    case CV_32F: buildLevels<float>(levels_, full, reduce); break;
    default: buildLevels<double>(levels_, full, reduce); break;
    }
}

// The texture code maps level-0 coordinates to level k by 2^-k and reads the
// image mean from the top texel, so both the sizes and the 1x1 top are required.
Mipmap Mipmap::fromLevels(const std::vector<Mat>& levels) {
    CV_Assert(!levels.empty() && "Mipmap::fromLevels: the list of levels is empty");
    checkSource(levels[0], "Mipmap::fromLevels: levels[0]");
    Mipmap pyramid;
    std::vector<Mat>& out = pyramid.levels_;
    out.push_back(levels[0]);
    for (size_t i = 1; i < levels.size(); ++i) {
        const Mat& prev = out.back();
        const Mat& next = levels[i];
        if (prev.size() == Size(1, 1))
            CV_Error(Error::StsBadSize, format("Mipmap::fromLevels: level %d is 1x1 but %d more levels follow it",
                                               (int)i - 1, (int)(levels.size() - i)));
        if (next.type() != out[0].type())
            CV_Error(Error::StsUnmatchedFormats,
                     format("Mipmap::fromLevels: level %d has type %s but level 0 has type %s", (int)i,
                            typeToString(next.type()).c_str(), typeToString(out[0].type()).c_str()));
        const Size expected((prev.cols + 1) / 2, (prev.rows + 1) / 2);
        if (next.dims > 2 || next.size() != expected)
            CV_Error(Error::StsBadSize,
                     format("Mipmap::fromLevels: level %d is %dx%d but must be %dx%d, "
                            "half of level %d (%dx%d) rounded up",
                            (int)i, next.cols, next.rows, expected.width, expected.height, (int)i - 1, prev.cols,
                            prev.rows));
        out.push_back(next);
    }
    const Size top = out.back().size();
    if (top != Size(1, 1))
        CV_Error(Error::StsBadSize, format("Mipmap::fromLevels: the last level (%d) is %dx%d; "
                                           "the pyramid must end at 1x1",
                                           (int)out.size() - 1, top.width, top.height));
    return pyramid;
}

int Mipmap::levels() const { return (int)levels_.size(); }

const Mat& Mipmap::level(int i) const {
    CV_CheckGE(i, 0, "Mipmap::level: the index must not be negative");
    if (i >= levels())
        CV_Error(Error::StsOutOfRange,
                 format("Mipmap::level: the index must be below levels(): no level %d in %d levels", i, levels()));
    return levels_[i];
}

Size Mipmap::size() const { return levels_[0].size(); }

int Mipmap::type() const { return levels_[0].type(); }

} // namespace mipwarp
} // namespace cv
