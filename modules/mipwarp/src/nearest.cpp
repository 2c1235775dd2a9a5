// INTER_NEAREST's copy: each destination pixel takes the source pixel at its
// point (nearest_points.cpp), or what the border mode puts there.
#include "nearest.hpp"

#include "border.hpp"
#include "destination.hpp"

#include <cstring>
#include <vector>

namespace cv {
namespace mipwarp {
namespace {

//! The border value as a pixel of `type`, channel c holding value[c % 4]
//! (cv::scalarToRawData's cycle, which it asserts for 4 channels at most).
std::vector<uchar> borderPixel(int type, const Scalar& value) {
    const int cn = CV_MAT_CN(type);
    Mat values(1, cn, CV_64F), pixel;
    for (int c = 0; c < cn; ++c) values.at<double>(c) = value[c % 4];
    values.convertTo(pixel, CV_MAT_DEPTH(type));
    return std::vector<uchar>(pixel.data, pixel.data + CV_ELEM_SIZE(type));
}

//! The rows of the destination; kBytes is the pixel's size, or 0 for any.
template <int kBytes>
class NearestRows : public ParallelLoopBody {
public:
    NearestRows(const Mat& src, const NearestPoints& points, Mat& dst, int borderMode, const Scalar& borderValue)
        : src_(src), points_(points), dst_(dst), mode_(borderMode), bytes_(src.elemSize()),
          border_(borderPixel(src.type(), borderValue)) {}

    void operator()(const Range& rows) const override {
        std::vector<int> ix(dst_.cols), iy(dst_.cols);
        const size_t bytes = kBytes ? kBytes : bytes_;
        for (int y = rows.start; y < rows.end; ++y) {
            points_.row(y, dst_.cols, ix.data(), iy.data());
            uchar* out = dst_.ptr(y);
            for (int x = 0; x < dst_.cols; ++x, out += bytes)
                if (const uchar* pixel = at(ix[x], iy[x])) std::memcpy(out, pixel, kBytes ? kBytes : bytes);
        }
    }

private:
    //! The pixel that (i, j) reads: the source's after extrapolation, the
    //! border value's, or nullptr where BORDER_TRANSPARENT leaves it.
    const uchar* at(int i, int j) const {
        if ((unsigned)i < (unsigned)src_.cols && (unsigned)j < (unsigned)src_.rows) return src_.ptr(j) + i * bytes_;
        if (mode_ == BORDER_TRANSPARENT) return nullptr;
        const int ii = borderIndex(i, src_.cols, mode_), jj = borderIndex(j, src_.rows, mode_);
        if (ii < 0 || jj < 0) return border_.data();
        return src_.ptr(jj) + ii * bytes_;
    }

    const Mat& src_;
    const NearestPoints& points_;
    Mat& dst_;
    int mode_;
    size_t bytes_;
    std::vector<uchar> border_;
};

template <int kBytes>
void runRows(const Mat& src, const NearestPoints& points, Mat& dst, int borderMode, const Scalar& borderValue) {
    parallel_for_(Range(0, dst.rows), NearestRows<kBytes>(src, points, dst, borderMode, borderValue),
                  std::max(1.0, dst.total() / 16384.0));
}

void run(const Mat& src, const NearestPoints& points, Mat& dst, int borderMode, const Scalar& borderValue) {
    switch (src.elemSize()) {
    case 1: return runRows<1>(src, points, dst, borderMode, borderValue);
    case 2: return runRows<2>(src, points, dst, borderMode, borderValue);
    case 3: return runRows<3>(src, points, dst, borderMode, borderValue);
    case 4: return runRows<4>(src, points, dst, borderMode, borderValue);
    case 6: return runRows<6>(src, points, dst, borderMode, borderValue);
    case 8: return runRows<8>(src, points, dst, borderMode, borderValue);
    case 12: return runRows<12>(src, points, dst, borderMode, borderValue);
    case 16: return runRows<16>(src, points, dst, borderMode, borderValue);
    default: return runRows<0>(src, points, dst, borderMode, borderValue);
    }
}

} // namespace

void renderNearest(const Mat& src, const NearestPoints& points, OutputArray _dst, Size dsize, int borderMode,
                   const Scalar& borderValue) {
    createDestination(_dst, dsize, src.type(), borderMode);
    Mat dst = _dst.getMat();
    renderApartFrom(src, dst, borderMode, [&](Mat& target) { run(src, points, target, borderMode, borderValue); });
}

} // namespace mipwarp
} // namespace cv
