// sRGB's transfer function (IEC 61966-2-1) as tables, computed once from its
// exact formula in double: the decode of every 8- and 16-bit code, and the
// linear values halfway between neighbouring codes, whose count at or below a
// linear value is its nearest code. The encode is so the decode's exact
// inverse to the nearest code, and encode(decode(v)) == v for every code
// (tests/test_linear_light.cpp checks all 256 and 65536).
#include "linear_light.hpp"

#include "arguments.hpp"

#include <algorithm>
#include <vector>

namespace cv {
namespace mipwarp {
namespace {

//! The linear value of a code's share u of its maximum: IEC 61966-2-1's decoding.
double decodeShare(double u) { return u <= 0.04045 ? u / 12.92 : std::pow((u + 0.055) / 1.055, 2.4); }

//! One code depth's tables: the linear value of every code, in [0, 1], and
//! the midpoints between neighbouring codes.
struct Codes {
    double maxCode;
    std::vector<float> linear;
    std::vector<double> midpoints;

    explicit Codes(int depth) : maxCode(depth == CV_8U ? 255.0 : 65535.0) {
        const int n = (int)maxCode + 1;
        linear.resize(n);
        midpoints.resize(n - 1);
        for (int v = 0; v < n; ++v) linear[v] = (float)decodeShare(v / maxCode);
        for (int v = 0; v + 1 < n; ++v) midpoints[v] = decodeShare((v + 0.5) / maxCode);
    }
    //! The nearest code to linear value x (a tie goes up; beyond [0, 1] saturated).
    int nearest(double x) const {
        return (int)(std::upper_bound(midpoints.begin(), midpoints.end(), x) - midpoints.begin());
    }
};

//! Each depth's tables, built on its first use (the 16-bit ones take 131071 pow calls).
const Codes& codesOf(int depth) {
    if (depth == CV_8U) {
        static const Codes codes8(CV_8U);
        return codes8;
    }
    static const Codes codes16(CV_16U);
    return codes16;
}

//! 8-bit codes in 16 bits of linear light and back: the fast pair of CV_8U
//! without alpha. The smallest step between codes' linear values is 19.9 of
//! 65535 (codes 0 and 1), so every code keeps a value of its own.
struct Codes8In16 {
    Mat toLinear;                     //!< 1x256 CV_16U, cv::LUT's table
    std::vector<uchar> fromLinear;    //!< 65536 codes
    Codes8In16() : toLinear(1, 256, CV_16U), fromLinear(65536) {
        const Codes& codes = codesOf(CV_8U);
        for (int v = 0; v < 256; ++v) toLinear.at<ushort>(v) = saturate_cast<ushort>(decodeShare(v / 255.0) * 65535.0);
        for (int l = 0; l < 65536; ++l) fromLinear[l] = (uchar)codes.nearest(l / 65535.0);
    }
};

const Codes8In16& codes8In16() {
    static const Codes8In16 codes;
    return codes;
}

//! The index of the alpha channel of a `cn`-channel image, -1 for none: the
//! last of 2 (grey and alpha) or 4 (colour and alpha), as image files hold it.
int alphaChannel(int cn) { return cn == 2 || cn == 4 ? cn - 1 : -1; }

void checkEncodedType(int type) {
    CV_CheckDepth(type, CV_MAT_DEPTH(type) == CV_8U || CV_MAT_DEPTH(type) == CV_16U,
                  "linear light decodes sRGB codes: the encoded image must be CV_8U or CV_16U");
}

//! Every row of `src` decoded into the float image `dst`, colour premultiplied by alpha.
template <class Code>
void decodeToFloat(const Mat& src, Mat& dst) {
    const Codes& codes = codesOf(src.depth());
    const int cn = src.channels(), alpha = alphaChannel(cn), width = src.cols;
    const float toShare = (float)(1.0 / codes.maxCode);
    parallel_for_(Range(0, src.rows), [&](const Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            const Code* in = src.ptr<Code>(y);
            float* out = dst.ptr<float>(y);
            for (int x = 0; x < width; ++x, in += cn, out += cn) {
                const float a = alpha < 0 ? 1.f : in[alpha] * toShare;
                for (int c = 0; c < cn; ++c) out[c] = c == alpha ? a : codes.linear[in[c]] * a;
            }
        }
    });
}

//! Every row of the float image `src` encoded into `dst`, colour divided by alpha first.
template <class Code>
void encodeFromFloat(const Mat& src, Mat& dst) {
    const Codes& codes = codesOf(dst.depth());
    const int cn = src.channels(), alpha = alphaChannel(cn), width = src.cols;
    const double maxCode = codes.maxCode;
    parallel_for_(Range(0, src.rows), [&](const Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            const float* in = src.ptr<float>(y);
            Code* out = dst.ptr<Code>(y);
            for (int x = 0; x < width; ++x, in += cn, out += cn) {
                const double a = alpha < 0 ? 1.0 : in[alpha];
                const Code alphaCode = saturate_cast<Code>(a * maxCode);
                for (int c = 0; c < cn; ++c)
                    out[c] = c == alpha ? alphaCode : alphaCode == 0 ? Code(0) : (Code)codes.nearest(in[c] / a);
            }
        }
    });
}

//! The CV_16U linear image `src` encoded into the CV_8U `dst` by the table.
void encode16To8(const Mat& src, Mat& dst) {
    const uchar* table = codes8In16().fromLinear.data();
    const int n = src.cols * src.channels();
    parallel_for_(Range(0, src.rows), [&](const Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            const ushort* in = src.ptr<ushort>(y);
            uchar* out = dst.ptr<uchar>(y);
            for (int i = 0; i < n; ++i) out[i] = table[in[i]];
        }
    });
}

} // namespace

int linearLightType(int type) {
    checkEncodedType(type);
    const int cn = CV_MAT_CN(type);
    return CV_MAKETYPE(CV_MAT_DEPTH(type) == CV_8U && alphaChannel(cn) < 0 ? CV_16U : CV_32F, cn);
}

void toLinearLight(InputArray src, OutputArray dst) {
    checkSource(src);
    checkEncodedType(src.type());
    const Mat image = src.getMat();
    const int type = linearLightType(image.type());
    if (CV_MAT_DEPTH(type) == CV_16U) return LUT(image, codes8In16().toLinear, dst);
    // A dst that is src is reallocated (the types differ), and image keeps src's pixels.
    dst.create(image.size(), type);
    Mat linear = dst.getMat();
    if (image.depth() == CV_8U) decodeToFloat<uchar>(image, linear);
    else decodeToFloat<ushort>(image, linear);
}

Scalar linearLightValue(const Scalar& value, int type) {
    const int cn = CV_MAT_CN(type), alpha = alphaChannel(cn), linearDepth = CV_MAT_DEPTH(linearLightType(type));
    const Codes& codes = codesOf(CV_MAT_DEPTH(type));
    const auto code = [&](double v) { return CV_MAT_DEPTH(type) == CV_8U ? (int)saturate_cast<uchar>(v)
                                                                         : (int)saturate_cast<ushort>(v); };
    const double a = alpha < 0 ? 1.0 : code(value[alpha]) / codes.maxCode;
    // The pixels' own tables, so that a border of a code comes back as that code.
    Scalar linear;
    for (int c = 0; c < 4; ++c)
        linear[c] = linearDepth == CV_16U ? codes8In16().toLinear.at<ushort>(code(value[c]))
                    : c == alpha          ? a
                                          : codes.linear[code(value[c])] * a;
    return linear;
}

void fromLinearLight(InputArray src, OutputArray dst, int type) {
    checkEncodedType(type);
    const Mat linear = src.getMat();
    CV_CheckTypeEQ(linear.type(), linearLightType(type), "src must be of linearLightType(type), as toLinearLight makes it");
    // A dst that is src is reallocated (the types differ), and linear keeps src's pixels.
    dst.create(linear.size(), type);
    Mat encoded = dst.getMat();
    if (linear.depth() == CV_16U) encode16To8(linear, encoded);
    else if (CV_MAT_DEPTH(type) == CV_8U) encodeFromFloat<uchar>(linear, encoded);
    else encodeFromFloat<ushort>(linear, encoded);
}

WarpPlan WarpPlan::inLinearLight() const {
    WarpParams linear = params_;
    linear.linearLight = false;
    const Mat M = affine_ ? Mat(Matx23d(toSource_.val)) : Mat(toSource_);
    return WarpPlan(srcSize(), linearLightType(srcType()), M, dsize(), interpolation() | WARP_INVERSE_MAP, borderMode_,
                    linear, affine_);
}

} // namespace mipwarp
} // namespace cv
