// The MIPmap pyramid (Williams 1983): each level is a 2x2 box reduction of the
// one below, with sizes rounded up. A texel of level k+1 is the exact mean of
// the level-0 pixels it covers: at an odd size the last child covers less of
// the image than the others, so children are weighted by the level-0 area they
// cover. The top level (1x1) is then exactly the mean of the image, which is
// what an ever larger footprint must converge to.
#include "arguments.hpp"
#include "channels.hpp"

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
// it, so that equal children give exactly their value in any precision.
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
    }
}

// The plain mean of four equal children, rounded half up for integer types as
// cv::resize rounds it; summed in pairs, so that equal children give their value.
template <typename T>
inline T mean4(T a, T b, T c, T d) {
    if constexpr (std::is_integral<T>::value) return (T)((a + b + c + d + 2) >> 2);
    else return ((a + b) + (c + d)) * T(0.25);
}

// The equal-children block in a plain loop: for two channels, which
// cv::resize's exact 2x path leaves out (it falls back to generic area weights
// that round differently), and for small integer levels, where a call of
// cv::resize costs more than its texels (about 2000 instructions, callgrind).
template <typename T>
void equalBlock(const Mat& src, Mat& dst, int evenCols, int evenRows) {
    const int cn = src.channels();
    for (int y = 0; y < evenRows; ++y) {
        const T* s0 = src.ptr<T>(2 * y);
        const T* s1 = src.ptr<T>(2 * y + 1);
        T* d = dst.ptr<T>(y);
        for (int i = 0; i < cn * evenCols; ++i) {
            const int j = 2 * i - i % cn; // first child's element of output element i
            d[i] = mean4<T>(s0[j], s0[j + cn], s1[j], s1[j + cn]);
        }
    }
}

//! Below this many elements (parents times channels) an integer level takes equalBlock.
constexpr int kSmallLevel = 256;

template <typename T>
void finishLevel(const Mat& src, Mat& dst, int evenCols, int evenRows, int span, Size full, bool byResize) {
    if (!byResize) equalBlock<T>(src, dst, evenCols, evenRows);
    for (int y = 0; y < dst.rows; ++y)
        for (int x = y < evenRows ? evenCols : 0; x < dst.cols; ++x) weightedTexel<T>(src, dst, x, y, span, full);
}

void downsample(const Mat& src, Mat& dst, int span, Size full);

// More than 4 channels: each channel downsampled as a one-channel image, so
// that its levels are those of the channel alone (cv::resize may sum other
// channel counts in another order, which moves a float's last place).
void downsampleByChannel(const Mat& src, Mat& dst, int span, Size full) {
    dst.create((src.rows + 1) / 2, (src.cols + 1) / 2, src.type());
    Mat channel(src.size(), src.depth()), reduced;
    for (int c = 0; c < src.channels(); ++c) {
        copyChannels(src, c, channel, 0, 1);
        downsample(channel, reduced, span, full);
        copyChannels(reduced, 0, dst, c, 1);
    }
}

// One level from the one below: `span` is the level-0 extent of a child texel.
// Where a parent's four children cover equal areas its texel is their plain
// mean, which is what cv::resize computes with INTER_AREA at an exact 2x
// (vectorised, and for integer types rounded as (a + b + c + d + 2) >> 2);
// the odd last column and row weigh their children by area. Two-channel
// images and small integer levels take equalBlock.
void downsample(const Mat& src, Mat& dst, int span, Size full) {
    if (src.channels() > 4) return downsampleByChannel(src, dst, span, full);
    dst.create((src.rows + 1) / 2, (src.cols + 1) / 2, src.type());
    const int evenRows = evenParents(src.rows, span, full.height);
    const int evenCols = evenRows > 0 ? evenParents(src.cols, span, full.width) : 0;
    const bool integer = src.depth() == CV_8U || src.depth() == CV_16U || src.depth() == CV_16S;
    const bool byResize = src.channels() != 2 && !(integer && evenCols * evenRows * src.channels() < kSmallLevel);
    if (byResize && evenCols > 0) {
        Mat inner = dst(Rect(0, 0, evenCols, evenRows));
        resize(src(Rect(0, 0, 2 * evenCols, 2 * evenRows)), inner, inner.size(), 0, 0, INTER_AREA);
    }
    switch (src.depth()) {
    case CV_8U: return finishLevel<uchar>(src, dst, evenCols, evenRows, span, full, byResize);
    case CV_16U: return finishLevel<ushort>(src, dst, evenCols, evenRows, span, full, byResize);
    case CV_16S: return finishLevel<short>(src, dst, evenCols, evenRows, span, full, byResize);
    case CV_32F: return finishLevel<float>(src, dst, evenCols, evenRows, span, full, byResize);
    default: return finishLevel<double>(src, dst, evenCols, evenRows, span, full, byResize);
    }
}

} // namespace

Mipmap::Mipmap(InputArray src) {
    checkSource(src, "Mipmap: src");
    const Size full = src.size();
    int count = 1; // levels down to 1x1
    for (int side = std::max(full.width, full.height); side > 1; side = (side + 1) / 2) ++count;
    levels_.reserve(count);
    levels_.push_back(src.getMat());
    for (int span = 1; levels_.back().cols > 1 || levels_.back().rows > 1; span *= 2) {
        Mat next;
        downsample(levels_.back(), next, span, full);
        levels_.push_back(next);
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
    CV_CheckLT(i, levels(), "Mipmap::level: the index must be below levels()");
    return levels_[i];
}

Size Mipmap::size() const { return levels_[0].size(); }

int Mipmap::type() const { return levels_[0].type(); }

} // namespace mipwarp
} // namespace cv
