// The MIPmap pyramid (Williams 1983): each level is a 2x2 box reduction of the
// one below, with sizes rounded up. A texel of level k+1 is the exact mean of
// the level-0 pixels it covers: at an odd size the last child covers less of
// the image than the others, so children are weighted by the level-0 area they
// cover. The top level (1x1) is then exactly the mean of the image, which is
// what an ever larger footprint must converge to.
#include "precomp.hpp"

namespace cv {
namespace mipwarp {
namespace {

// Level-0 pixels covered by texel `j` of a level whose texels span `span`
// level-0 pixels, in an image `full` pixels long.
inline int coverage(int j, int span, int full) { return std::min(span, full - j * span); }

template <typename T>
struct BoxAverage4;
template <>
struct BoxAverage4<uchar> {
    static uchar run(int a, int b, int c, int d) { return (uchar)((a + b + c + d + 2) >> 2); }
};
template <>
struct BoxAverage4<ushort> {
    static ushort run(int a, int b, int c, int d) { return (ushort)((a + b + c + d + 2) >> 2); }
};
template <>
struct BoxAverage4<float> {
    static float run(float a, float b, float c, float d) { return (a + b + c + d) * 0.25f; }
};
template <>
struct BoxAverage4<double> {
    static double run(double a, double b, double c, double d) { return (a + b + c + d) * 0.25; }
};

// One level from the one below: `span` is the level-0 extent of a child texel.
template <typename T>
class Downsample : public ParallelLoopBody {
public:
    Downsample(const Mat& src, Mat& dst, int span, Size full)
        : src_(src), dst_(dst), span_(span), full_(full) {}

    void operator()(const Range& rows) const override {
        const int cn = src_.channels();
        const int dw = dst_.cols;
        // Columns whose two children both exist and cover equal areas.
        const int evenCols = (src_.cols % 2 == 0 && coverage(src_.cols - 1, span_, full_.width) < span_)
                                 ? dw - 1 : src_.cols / 2;
        for (int y = rows.start; y < rows.end; ++y) {
            const int y0 = 2 * y, y1 = std::min(2 * y + 1, src_.rows - 1);
            const double wy0 = coverage(y0, span_, full_.height);
            const double wy1 = y1 != y0 ? coverage(y1, span_, full_.height) : 0.0;
            const T* s0 = src_.ptr<T>(y0);
            const T* s1 = src_.ptr<T>(y1);
            T* d = dst_.ptr<T>(y);
            const bool evenRow = wy0 == wy1;
            int x = 0;
            if (evenRow) {
                for (; x < evenCols; ++x)
                    for (int c = 0; c < cn; ++c) {
                        const int i0 = 2 * x * cn + c, i1 = i0 + cn;
                        d[x * cn + c] = BoxAverage4<T>::run(s0[i0], s0[i1], s1[i0], s1[i1]);
                    }
            }
            for (; x < dw; ++x) weightedTexel(s0, s1, wy0, wy1, x, d + x * cn, cn);
        }
    }

private:
    // A texel at an odd edge: children weighted by the level-0 area they cover.
    void weightedTexel(const T* s0, const T* s1, double wy0, double wy1, int x, T* out, int cn) const {
        const int x0 = 2 * x, x1 = std::min(2 * x + 1, src_.cols - 1);
        const double wx0 = coverage(x0, span_, full_.width);
        const double wx1 = x1 != x0 ? coverage(x1, span_, full_.width) : 0.0;
        const double norm = 1.0 / ((wx0 + wx1) * (wy0 + wy1));
        for (int c = 0; c < cn; ++c) {
            const double sum = wy0 * (wx0 * s0[x0 * cn + c] + wx1 * s0[x1 * cn + c]) +
                               wy1 * (wx0 * s1[x0 * cn + c] + wx1 * s1[x1 * cn + c]);
            out[c] = saturate_cast<T>(sum * norm);
        }
    }

    const Mat& src_;
    Mat& dst_;
    int span_;
    Size full_;
};

void downsample(const Mat& src, Mat& dst, int span, Size full) {
    dst.create((src.rows + 1) / 2, (src.cols + 1) / 2, src.type());
    const Range rows(0, dst.rows);
    const double stripes = std::max(1.0, dst.total() / 65536.0);
    switch (src.depth()) {
    case CV_8U: parallel_for_(rows, Downsample<uchar>(src, dst, span, full), stripes); break;
    case CV_16U: parallel_for_(rows, Downsample<ushort>(src, dst, span, full), stripes); break;
    case CV_32F: parallel_for_(rows, Downsample<float>(src, dst, span, full), stripes); break;
    default: parallel_for_(rows, Downsample<double>(src, dst, span, full), stripes); break;
    }
}

void checkLevelZero(InputArray src) {
    CV_Assert(!src.empty() && "Mipmap: the source image is empty");
    const int depth = src.depth(), cn = src.channels();
    CV_CheckDepth(depth, depth == CV_8U || depth == CV_16U || depth == CV_32F || depth == CV_64F,
                  "Mipmap: the source depth must be CV_8U, CV_16U, CV_32F or CV_64F");
    CV_Check(cn, cn >= 1 && cn <= 4, "Mipmap: the source must have 1 to 4 channels");
    CV_Assert(src.dims() <= 2 && "Mipmap: the source must be a 2-D image");
}

} // namespace

Mipmap::Mipmap(InputArray src) {
    checkLevelZero(src);
    levels_.push_back(src.getMat());
    const Size full = levels_[0].size();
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
    checkLevelZero(levels[0]);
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
