// FILTER_TRILINEAR's row kernel for 8-bit and float images on a
// ProjectiveRun: each pixel's centre and level of detail from the matrix, and
// its two levels' bilinear positions and weights, as many pixels at a time as
// the build's vectors hold (Highway: 4 on SSE4, 8 on AVX2, 16 on AVX3, 1 on
// SCALAR, every lane doing the same arithmetic, so that every build gives the
// same pixels); then per pixel its taps, in fixed point as cv::remap reads
// 8-bit images, in float as lerps for float images. It differs from
// TrilinearFilter::sample by far less than a grey level
// (tests/test_trilinear_paths.cpp; docs/derivations.md).
#include "block_sums-inl.h"
#include "footprint_classifier.hpp"
#include "level_access-inl.h"

#include <cmath>
#include <cstring>

#if defined(MIPWARP_TRILINEAR_ROWS_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_TRILINEAR_ROWS_INL_H
#undef MIPWARP_TRILINEAR_ROWS_INL_H
#else
#define MIPWARP_TRILINEAR_ROWS_INL_H
#endif

MIPWARP_SIMD_BEGIN

namespace hn = ::hwy::HWY_NAMESPACE;

//! The row kernel's vectors: floats and int32 as wide as the build's
//! registers, and doubles for the centres, half as many per vector.
using RowD = hn::ScalableTag<float>;
using RowDI = hn::RebindToSigned<RowD>;
using RowDD = hn::ScalableTag<double>;
using RowV = hn::Vec<RowD>;
using RowVI = hn::Vec<RowDI>;

//! log2(x) for positive normal x: the exponent bits plus a polynomial in the
//! mantissa 1 + t, t in [0, 1), fitted to log2(1 + t) within 2.2e-6 (libm
//! would be a call per pixel; a lambda that close moves no blend visibly).
//! Multiplies and adds apart, as without a fused multiply-add.
inline RowV log2Approx(RowV x) {
    const RowD d;
    const RowDI di;
    const RowVI bits = hn::BitCast(di, x);
    const RowV exponent = hn::ConvertTo(d, hn::Sub(hn::ShiftRight<23>(bits), hn::Set(di, 127)));
    const RowV t = hn::Sub(hn::BitCast(d, hn::Or(hn::And(bits, hn::Set(di, 0x7fffff)), hn::Set(di, 0x3f800000))),
                           hn::Set(d, 1.f));
    static const float c[] = {1.4425531480f, -0.7182819762f, 0.4582711355f,
                              -0.2795389268f, 0.1234523171f, -0.0264577676f};
    RowV p = hn::Set(d, c[5]);
    for (int i = 4; i >= 0; --i) p = hn::Add(hn::Mul(p, t), hn::Set(d, c[i]));
    return hn::Add(exponent, hn::Mul(p, t));
}

//! The centres (in double) and the Jacobian rule's lambda (in float, from
//! the analytic Jacobian) of the pixels of row y under the
//! destination-to-source matrix (docs/derivations.md). The matrix is scaled
//! by a power of two to entries near 1, which changes no rounding and keeps
//! float in range. A centre past the edges of a source of `size` moves by
//! whole periods (`period`, the classifier's under BORDER_WRAP and
//! BORDER_REFLECT*, 0 for none) nearest to them, in double, as the footprint
//! classifier moves it (footprint_classifier.cpp), so that float keeps it
//! precise.
class RowGeometry {
public:
    RowGeometry(const glm::dmat3& toSource, int y, const glm::dvec2& period, const glm::dvec2& size)
        : period_(period), size_(size) {
        double largest = 0; // cv::norm(NORM_INF)
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) largest = std::max(largest, std::abs(toSource[c][r]));
        int e;
        std::frexp(largest, &e);
        const glm::dmat3 M = toSource * std::ldexp(1.0, -e);
        const auto H = [&](int r, int c) { return M[c][r]; };
        cx_ = H(0, 1) * y + H(0, 2), cy_ = H(1, 1) * y + H(1, 2), cz_ = H(2, 1) * y + H(2, 2);
        h0x_ = H(0, 0), h0y_ = H(1, 0), h0z_ = H(2, 0);
        const double ax = H(0, 0) * cz_ - cx_ * H(2, 0), ay = H(1, 0) * cz_ - cy_ * H(2, 0);
        dx2_ = (float)(ax * ax + ay * ay);
        // The numerator of d(u, v)/dY is b0 + X b1.
        b0x_ = (float)(H(0, 1) * cz_ - cx_ * H(2, 1));
        b0y_ = (float)(H(1, 1) * cz_ - cy_ * H(2, 1));
        b1x_ = (float)(H(0, 1) * H(2, 0) - H(0, 0) * H(2, 1));
        b1y_ = (float)(H(1, 1) * H(2, 0) - H(1, 0) * H(2, 1));
    }

    //! Pixels x .. x + n - 1, n rounded up to whole vectors (within
    //! `capacity`): their centres h.xy / h.z, with h = H (X, y, 1) from X
    //! itself, and lambda.
    void compute(int x, int n, float* u, float* v, float* lambda) const {
        alignas(64) float rz[kCapacity];
        // The choice made once, outside the vector loop: GCC 12 at -O3
        // if-converts a test inside it into an AVX-512 mask of one lane.
        if (period_.x > 0) centres<true>(x, n, u, v, rz);
        else centres<false>(x, n, u, v, rz);
        const RowD d;
        for (int i = 0; i < n; i += (int)hn::Lanes(d)) {
            const RowV X = hn::Iota(d, (float)(x + i));
            const RowV bx = hn::Add(hn::Set(d, b0x_), hn::Mul(X, hn::Set(d, b1x_)));
            const RowV by = hn::Add(hn::Set(d, b0y_), hn::Mul(X, hn::Set(d, b1y_)));
            const RowV r = hn::LoadU(d, rz + i), r2 = hn::Mul(r, r);
            // Divided by h.z^2 twice, so that the intermediate, rho^2 h.z^2,
            // stays in range wherever rho^2 does.
            const RowV b2 = hn::Add(hn::Mul(bx, bx), hn::Mul(by, by));
            const RowV rho2 = hn::Mul(hn::Mul(hn::Max(hn::Set(d, dx2_), b2), r2), r2);
            // The floor keeps log2 on normal numbers; any lambda <= 0 magnifies.
            hn::StoreU(hn::Mul(hn::Set(d, 0.5f), log2Approx(hn::Max(rho2, hn::Set(d, 1e-30f)))), d, lambda + i);
        }
    }

    //! Pixels per call at most; a multiple of every build's vector.
    static constexpr int kCapacity = 64;

private:
    //! The centres of pixels x .. x + n - 1 and 1 / h.z, moved by whole periods where kPeriodic.
    template <bool kPeriodic>
    void centres(int x, int n, float* u, float* v, float* rz) const {
        const RowDD dd;
        const hn::Rebind<float, RowDD> dh;
        // c less floor(past / period + 1/2) periods, `past` how far c lies
        // past the source's edges [-1/2, size - 1/2).
        const auto moved = [&](hn::Vec<RowDD> c, double period, double size) {
            if constexpr (!kPeriodic) return c;
            const auto p = hn::Set(dd, period), half = hn::Set(dd, 0.5), high = hn::Set(dd, size - 0.5);
            const auto past = hn::IfThenElse(hn::Lt(c, hn::Neg(half)), hn::Add(c, half),
                                             hn::IfThenElseZero(hn::Ge(c, high), hn::Sub(c, high)));
            return hn::Sub(c, hn::Mul(hn::Floor(hn::Add(hn::Div(past, p), half)), p));
        };
        for (int i = 0; i < n; i += (int)hn::Lanes(dd)) {
            const auto X = hn::Iota(dd, (double)(x + i));
            const auto hx = hn::Add(hn::Set(dd, cx_), hn::Mul(X, hn::Set(dd, h0x_)));
            const auto hy = hn::Add(hn::Set(dd, cy_), hn::Mul(X, hn::Set(dd, h0y_)));
            const auto hz = hn::Add(hn::Set(dd, cz_), hn::Mul(X, hn::Set(dd, h0z_)));
            const auto r = hn::Div(hn::Set(dd, 1.0), hz);
            hn::StoreU(hn::DemoteTo(dh, moved(hn::Mul(hx, r), period_.x, size_.x)), dh, u + i);
            hn::StoreU(hn::DemoteTo(dh, moved(hn::Mul(hy, r), period_.y, size_.y)), dh, v + i);
            hn::StoreU(hn::DemoteTo(dh, r), dh, rz + i);
        }
    }

    glm::dvec2 period_, size_;
    double cx_, cy_, cz_;    //!< h at X = 0
    double h0x_, h0y_, h0z_; //!< h's change per pixel
    float dx2_;              //!< |numerator of d(u, v)/dX|^2
    float b0x_, b0y_, b1x_, b1y_; //!< numerator of d(u, v)/dY: b0 + X b1
};

//! How a row kernel weighs one level's four taps: 8-bit texels by bilinear
//! weights times the level's share of the blend, as integers in units of
//! 2^-kBits paired for a dot product, (w00, w01) and (w10, w11) for the two
//! rows, whose sum is 1 to within 4 units; float texels by the fractions fx
//! and fy of two lerps (exact on a constant image), the blend kept apart.
template <typename T>
struct TapWeights {
    static constexpr int kBits = 14;
    using Type = int;
    static void compute(RowV fx, RowV fy, RowV share, Type* first, Type* second, int i) {
        const RowD d;
        const RowV gx = hn::Sub(hn::Set(d, 1.f), fx);
        const RowV top = hn::Sub(share, hn::Mul(fy, share)), bottom = hn::Mul(fy, share);
        const auto pair = [&](RowV rowShare) {
            return hn::Or(roundNonNegative(hn::Mul(gx, rowShare)),
                          hn::ShiftLeft<16>(roundNonNegative(hn::Mul(fx, rowShare))));
        };
        hn::StoreU(pair(top), RowDI(), first + i);
        hn::StoreU(pair(bottom), RowDI(), second + i);
    }
    static RowV unit() { return hn::Set(RowD(), (float)(1 << kBits)); }
};
template <>
struct TapWeights<float> {
    using Type = float;
    static void compute(RowV fx, RowV fy, RowV, Type* first, Type* second, int i) {
        hn::StoreU(fx, RowD(), first + i);
        hn::StoreU(fy, RowD(), second + i);
    }
    static RowV unit() { return hn::Set(RowD(), 1.f); }
};

//! TrilinearFilter::sample over runs of a row, for 8-bit and float texels.
template <typename T, int CN>
class TrilinearRows {
public:
    TrilinearRows(const Texture<T, CN>& tex, int interpolation) : tex_(tex), linear_(interpolation == INTER_LINEAR) {
        // One entry past the top, which the coarse taps of a magnified pixel
        // index when the pyramid has a single level (whose pixels all go to
        // the reference: a 1x1 level has no taps inside).
        for (int k = 0; k <= tex.top() + 1; ++k) {
            const Mat& m = tex.level(std::min(k, tex.top()));
            data_.push_back(m.data);
            steps_.push_back((ptrdiff_t)m.step[0]);
        }
        // Beyond 2^24 texels a float no longer holds every texel index exactly:
        // an extent far below 0 sends every pixel to the reference.
        const Mat& base = tex.level(0);
        const bool exact = std::max(base.cols, base.rows) <= (1 << 24);
        width_ = exact ? (float)base.cols : -1e30f;
        height_ = exact ? (float)base.rows : -1e30f;
        size_ = glm::dvec2(base.cols, base.rows);
        period_ = FootprintClassifier(base.size(), tex.borderMode()).period();
        extends_ = tex.borderMode() != BORDER_CONSTANT && tex.borderMode() != BORDER_TRANSPARENT;
    }

    //! Under the modes that extend the image the kernel moves each centre by
    //! whole periods itself, as the classifier does (BORDER_WRAP and
    //! BORDER_REFLECT*), and reads the taps within the levels' margins
    //! (padded_levels.hpp), so it may shade any footprint the classifier
    //! would filter: those past the margins go to the reference.
    bool extends() const { return extends_; }

    //! Pixels `xs` of row y, whose footprints under H lie inside the source
    //! (or, where extends(), anywhere the classifier filters them), into
    //! `out`, the destination row. A pixel whose taps the kernel does not
    //! read straight from the levels' rows (near their edges, or magnified
    //! under another interpolation than INTER_LINEAR) goes to reference(u, v,
    //! lambda, pixel): TrilinearFilter::sample, saturated into the pixel. So
    //! does, for 8-bit texels, the run's last pixel, so that the kernel may
    //! store a 3-channel pixel as a word, whose fourth byte the next pixel
    //! overwrites; and, for float texels, a pixel whose value is not finite,
    //! so that a NaN or an infinity reaches only the pixels that weigh it.
    template <class Reference>
    void shade(const glm::dmat3& H, int y, Range xs, T* out, Reference&& reference) const {
        const RowGeometry geometry(H, y, period_, size_);
        // Locals, which the stores through `out` cannot alias.
        const uchar* const* data = data_.data();
        const ptrdiff_t* steps = steps_.data();
        Chunk chunk;
        for (int x0 = xs.start; x0 < xs.end; x0 += kChunk) {
            const int n = std::min(kChunk, xs.end - x0);
            geometry.compute(x0, n, chunk.u, chunk.v, chunk.lambda);
            for (int i = 0; i < n; i += (int)hn::Lanes(RowD())) prepare(chunk, i);
            if (kByteTexels && x0 + n == xs.end) chunk.level[n - 1] = -1;
            for (int i = 0; i < n; ++i) {
                T* pixel = out + (x0 + i) * CN;
                const int k = chunk.level[i];
                if (k < 0 || !shadePixel(data, steps, k, chunk, i, pixel))
                    reference(chunk.u[i], chunk.v[i], chunk.lambda[i], pixel);
            }
        }
    }

private:
    static constexpr bool kByteTexels = std::is_same<T, uchar>::value;
    static_assert(kByteTexels || std::is_same<T, float>::value, "the row kernel reads 8-bit or float texels");
    static constexpr int kChunk = RowGeometry::kCapacity;
    using Weight = typename TapWeights<T>::Type;

    //! One level's bilinear taps: the row and the element column of the
    //! top-left texel, and its TapWeights. The row times the level's step is
    //! taken per pixel, where the level is a scalar.
    struct Taps {
        alignas(64) int row[kChunk], column[kChunk];
        alignas(64) Weight first[kChunk], second[kChunk];
    };

    //! What the kernel needs of each pixel of a chunk.
    struct Chunk {
        alignas(64) float u[kChunk], v[kChunk], lambda[kChunk]; //!< for the reference
        //! The fine level, k + 1 the coarse one; -1 for the reference. A
        //! magnified pixel reads level 0 (and level 1 with weight 0).
        alignas(64) int level[kChunk];
        alignas(64) float blend[kChunk]; //!< the coarse level's share, for float texels
        Taps fine, coarse;
    };

    //! TrilinearFilter::sample's choice of levels and blend, and the taps, of
    //! the vector of pixels from i on.
    void prepare(Chunk& c, int i) const {
        const RowD d;
        const RowDI di;
        const RowV U = hn::LoadU(d, c.u + i), V = hn::LoadU(d, c.v + i), lambda = hn::LoadU(d, c.lambda + i);
        const RowV half = hn::Set(d, 0.5f), zero = hn::Zero(d);
        // lambda clamped to [0, top], a NaN to 0; k <= top - 1, so that lod =
        // top blends fully into the top. A magnified pixel, lod 0, reads level
        // 0 at (U, V).
        const RowV lod = hn::Min(hn::IfThenElseZero(hn::Gt(lambda, zero), lambda), hn::Set(d, (float)tex_.top()));
        const RowV kf = hn::Min(hn::Trunc(lod), hn::Set(d, (float)std::max(tex_.top() - 1, 0)));
        const RowVI k = hn::ConvertTo(di, kf);
        const RowV blend = hn::Sub(lod, kf);
        // toLevel() at k and k + 1, with levelScale(k) from its exponent bits.
        const RowV scale = hn::BitCast(d, hn::ShiftLeft<23>(hn::Sub(hn::Set(di, 127), k)));
        const RowV Uh = hn::Add(U, half), Vh = hn::Add(V, half);
        const RowV xf = hn::Sub(hn::Mul(Uh, scale), half), yf = hn::Sub(hn::Mul(Vh, scale), half);
        const RowV coarse = hn::Mul(scale, half);
        const RowV xc = hn::Sub(hn::Mul(Uh, coarse), half), yc = hn::Sub(hn::Mul(Vh, coarse), half);
        // The taps of both levels readable within the levels' margin m:
        // ix >= -m, ix + 1 + kReadMargin < cols_k + m (cols_k = ceil(width
        // 2^-k)) and likewise for the rows, tested on the fine level with
        // bounds that cover the coarse one (x_k+1 = x_k / 2 - 1/4), alike for
        // every channel count.
        const RowV low = hn::Set(d, 0.5f - (float)tex_.margin());
        const RowV highX = hn::Sub(hn::Mul(hn::Set(d, width_), scale), hn::Set(d, 2.5f + kReadMargin - tex_.margin()));
        const RowV highY = hn::Sub(hn::Mul(hn::Set(d, height_), scale), hn::Set(d, 1.5f - tex_.margin()));
        const auto inside = hn::And(hn::And(hn::Ge(xf, low), hn::Lt(xf, highX)), hn::And(hn::Ge(yf, low), hn::Lt(yf, highY)));
        const auto read = linear_ ? inside : hn::And(inside, hn::Gt(lambda, zero));
        hn::StoreU(hn::IfThenElse(hn::RebindMask(di, read), k, hn::Set(di, -1)), di, c.level + i);
        hn::StoreU(blend, d, c.blend + i);
        const RowV unit = TapWeights<T>::unit();
        const RowV coarseShare = hn::Mul(blend, unit);
        taps(xf, yf, hn::Sub(unit, coarseShare), read, c.fine, i);
        taps(xc, yc, coarseShare, read, c.coarse, i);
    }

    //! bilinear()'s taps at level coordinates (x, y), weighed by `share`.
    //! Where they are read, x and y lie within the levels' margin; elsewhere
    //! the position is 0, so that no index overflows.
    template <class Mask>
    static void taps(RowV x, RowV y, RowV share, Mask read, Taps& t, int i) {
        const RowD d;
        const RowDI di;
        const RowVI ix = hn::ConvertTo(di, hn::Floor(hn::IfThenElseZero(read, x)));
        const RowVI iy = hn::ConvertTo(di, hn::Floor(hn::IfThenElseZero(read, y)));
        const RowV fx = hn::Sub(x, hn::ConvertTo(d, ix)), fy = hn::Sub(y, hn::ConvertTo(d, iy));
        hn::StoreU(iy, di, t.row + i);
        hn::StoreU(CN == 1 ? ix : CN == 2 ? hn::Add(ix, ix) : CN == 3 ? hn::Add(hn::Add(ix, ix), ix) : hn::ShiftLeft<2>(ix),
                   di, t.column + i);
        TapWeights<T>::compute(fx, fy, share, t.first, t.second, i);
    }

    //! Pixel i of the chunk from levels k and k + 1; false where the reference
    //! shades it instead.
    static bool shadePixel(const uchar* const* data, const ptrdiff_t* steps, int k, const Chunk& c, int i, T* pixel) {
        if constexpr (kByteTexels) {
            store8(taps8(data, steps, k, c, i), pixel);
            return true;
        } else {
            float fine[CN], coarse[CN];
            lerps(data[k], steps[k], c.fine, i, fine);
            lerps(data[k + 1], steps[k + 1], c.coarse, i, coarse);
            const float blend = c.blend[i];
            bool finite = true;
            for (int ch = 0; ch < CN; ++ch) {
                const float value = fine[ch] + blend * (coarse[ch] - fine[ch]);
                finite = finite && std::isfinite(value);
                pixel[ch] = value;
            }
            return finite;
        }
    }

    //! Float texels: the bilinear value of pixel i's taps on the level at
    //! `data`, lerped along both rows and then between them.
    static void lerps(const uchar* data, ptrdiff_t step, const Taps& t, int i, float* out) {
        const float* top = (const float*)(data + (ptrdiff_t)t.row[i] * step) + t.column[i];
        const float* bottom = (const float*)((const uchar*)top + step);
        const float fx = t.first[i], fy = t.second[i];
        for (int ch = 0; ch < CN; ++ch) {
            const float a = top[ch] + fx * (top[CN + ch] - top[ch]);
            const float b = bottom[ch] + fx * (bottom[CN + ch] - bottom[ch]);
            out[ch] = a + fy * (b - a);
        }
    }

#if HWY_TARGET != HWY_SCALAR
    using Sums = hn::Full128<int32_t>;
    //! 8-bit taps' sums, channel c in lane c.
    using TapSums = hn::Vec<Sums>;

    //! One row's two texels (ix, iy) and (ix + 1, iy) at p, in 8 bytes. Up
    //! to two channels the pair's bytes are read alone; three and four read
    //! 8 bytes, which stay in the row where ix + 2 < cols_k.
    static hn::Vec<hn::Full64<uint8_t>> pair(const uchar* p) {
        const hn::Full64<uint8_t> d;
        if constexpr (CN > 2) {
            return hn::LoadU(d, p);
        } else {
            uint64_t bytes = 0;
            std::memcpy(&bytes, p, 2 * CN);
            return hn::BitCast(d, hn::Set(hn::Full64<uint64_t>(), bytes));
        }
    }

    //! Pixel i's four taps on the level at `data`: the top row's pair in the
    //! low 8 bytes, the bottom row's in the high 8.
    static hn::Vec<hn::Full128<uint8_t>> square(const uchar* data, ptrdiff_t step, const Taps& t, int i) {
        const uchar* p = data + (ptrdiff_t)t.row[i] * step + t.column[i];
        return hn::Combine(hn::Full128<uint8_t>(), pair(p + step), pair(p));
    }

    //! The weighted sums of the squares in each 128-bit block of `squares`,
    //! channel c in lane c of the block, with the TapWeights pairs `first`
    //! (top row) and `second` (bottom row) spread over the block. Each row's
    //! second texel shifted under its first and interleaved with it gives the
    //! pairs (t0 c0, t1 c0, t0 c1, t1 c1, ...), widened to 16 bits, that a
    //! widening multiply-add of pairs weighs (pmaddwd).
    template <class D8>
    static hn::Vec<hn::Repartition<int32_t, D8>> weighSquares(D8 d8, hn::Vec<D8> squares,
                                                               hn::Vec<hn::Repartition<int32_t, D8>> first,
                                                               hn::Vec<hn::Repartition<int32_t, D8>> second) {
        const hn::Repartition<int16_t, D8> d16;
        const hn::Repartition<int32_t, D8> d32;
        const auto shifted = hn::BitCast(d8, hn::ShiftRight<8 * CN>(hn::BitCast(hn::Repartition<uint64_t, D8>(), squares)));
        const auto top = hn::BitCast(d16, hn::ZipLower(hn::InterleaveLower(d8, squares, shifted), hn::Zero(d8)));
        const auto bottom = hn::BitCast(d16, hn::ZipLower(hn::InterleaveUpper(d8, squares, shifted), hn::Zero(d8)));
        auto odd = hn::Zero(d32);
        auto sum = hn::ReorderWidenMulAccumulate(d32, top, hn::BitCast(d16, first), hn::Zero(d32), odd);
        sum = hn::ReorderWidenMulAccumulate(d32, bottom, hn::BitCast(d16, second), sum, odd);
        return hn::RearrangeToOddPlusEven(sum, odd);
    }

    //! 8-bit texels: the weighted sum of pixel i's taps on levels k and k + 1,
    //! channel c in lane c: integers, so that every channel count and every
    //! build adds them alike, in any order. With 256-bit vectors (AVX2, AVX3)
    //! the two levels' squares are the two blocks of one vector; otherwise one
    //! level at a time.
    static TapSums taps8(const uchar* const* data, const ptrdiff_t* steps, int k, const Chunk& c, int i) {
        const Sums d32;
#if HWY_CAP_GE256
        const hn::Full256<uint8_t> d8;
        const hn::Full256<int32_t> d32x2;
        const auto squares = hn::Combine(d8, square(data[k + 1], steps[k + 1], c.coarse, i),
                                         square(data[k], steps[k], c.fine, i));
        const auto sums = weighSquares(d8, squares,
                                       hn::Combine(d32x2, hn::Set(d32, c.coarse.first[i]), hn::Set(d32, c.fine.first[i])),
                                       hn::Combine(d32x2, hn::Set(d32, c.coarse.second[i]), hn::Set(d32, c.fine.second[i])));
        return hn::Add(hn::LowerHalf(d32, sums), hn::UpperHalf(d32, sums));
#else
        const hn::Full128<uint8_t> d8;
        const auto level = [&](int kk, const Taps& t) {
            return weighSquares(d8, square(data[kk], steps[kk], t, i), hn::Set(d32, t.first[i]), hn::Set(d32, t.second[i]));
        };
        return hn::Add(level(k, c.fine), level(k + 1, c.coarse));
#endif
    }

    //! The sum rounded to texels and saturated (through int16, as packs then
    //! packus), into the pixel (and, for three channels, the byte after it).
    static void store8(TapSums sum, uchar* pixel) {
        constexpr int kBits = TapWeights<uchar>::kBits;
        const TapSums rounded = hn::ShiftRight<kBits>(hn::Add(sum, hn::Set(Sums(), 1 << (kBits - 1))));
        const uint32_t word =
            hn::GetLane(hn::BitCast(hn::Full32<uint32_t>(), hn::DemoteTo(hn::Full32<uint8_t>(), rounded)));
        std::memcpy(pixel, &word, CN == 3 ? 4 : CN);
    }
#else
    //! SCALAR's vectors have one lane: the same integer taps a channel at a
    //! time, channel c in sums[c].
    struct TapSums {
        int sums[CN] = {};
    };

    static TapSums taps8(const uchar* const* data, const ptrdiff_t* steps, int k, const Chunk& c, int i) {
        TapSums s;
        for (int level = 0; level < 2; ++level) {
            const Taps& t = level == 0 ? c.fine : c.coarse;
            const uchar* top = data[k + level] + (ptrdiff_t)t.row[i] * steps[k + level] + t.column[i];
            const uchar* bottom = top + steps[k + level];
            const int w00 = t.first[i] & 0xffff, w01 = t.first[i] >> 16;
            const int w10 = t.second[i] & 0xffff, w11 = t.second[i] >> 16;
            for (int ch = 0; ch < CN; ++ch)
                s.sums[ch] += top[ch] * w00 + top[CN + ch] * w01 + bottom[ch] * w10 + bottom[CN + ch] * w11;
        }
        return s;
    }

    static void store8(const TapSums& sum, uchar* pixel) {
        constexpr int kBits = TapWeights<uchar>::kBits;
        for (int ch = 0; ch < CN; ++ch)
            pixel[ch] = (uchar)std::min(std::max((sum.sums[ch] + (1 << (kBits - 1))) >> kBits, 0), 255);
    }
#endif

    const Texture<T, CN>& tex_;
    bool linear_; //!< magnification is INTER_LINEAR, which the kernel reads itself
    std::vector<const uchar*> data_; //!< each level's first row
    std::vector<ptrdiff_t> steps_;   //!< and its bytes per row
    float width_, height_;           //!< level 0's extent
    glm::dvec2 period_{0.0, 0.0};    //!< the centres' period (the classifier's), 0 where none
    glm::dvec2 size_{0.0, 0.0};      //!< level 0's texels
    bool extends_ = false;           //!< a mode that extends the image
};

MIPWARP_SIMD_END

#endif
