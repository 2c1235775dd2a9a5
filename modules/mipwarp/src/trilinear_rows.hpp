// FILTER_TRILINEAR's row kernel for 8-bit images on a ProjectiveRun: each
// pixel's centre and level of detail from the matrix, four pixels at a time,
// then its two levels' bilinear taps in fixed point as cv::remap reads 8-bit
// images. It differs from TrilinearFilter::sample by far less than a grey
// level (tests/test_fast_paths.cpp; docs/derivations.md).
#include "level_access.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <cstring>

#if defined(MIPWARP_TRILINEAR_ROWS_HPP) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_TRILINEAR_ROWS_HPP
#undef MIPWARP_TRILINEAR_ROWS_HPP
#else
#define MIPWARP_TRILINEAR_ROWS_HPP
#endif

MIPWARP_SIMD_BEGIN

//! log2(x) for positive normal x: the exponent bits plus a polynomial in the
//! mantissa 1 + t, t in [0, 1), fitted to log2(1 + t) within 2.2e-6 (libm
//! would be a call per pixel; a lambda that close moves no blend visibly).
inline v_float32x4 log2Approx(const v_float32x4& x) {
    const v_int32x4 bits = v_reinterpret_as_s32(x);
    const v_float32x4 exponent = v_cvt_f32(v_shr<23>(bits) - v_setall_s32(127));
    const v_float32x4 t =
        v_reinterpret_as_f32((bits & v_setall_s32(0x7fffff)) | v_setall_s32(0x3f800000)) - v_setall_f32(1.f);
    static const float c[] = {1.4425531480f, -0.7182819762f, 0.4582711355f,
                              -0.2795389268f, 0.1234523171f, -0.0264577676f};
    v_float32x4 p = v_setall_f32(c[5]);
    for (int i = 4; i >= 0; --i) p = p * t + v_setall_f32(c[i]);
    return exponent + p * t;
}

//! The centres (in double, h stepped along the row) and the Jacobian rule's
//! lambda (in float, from the analytic Jacobian) along row y under the
//! destination-to-source matrix, four pixels at a time from pixel x on
//! (docs/derivations.md). The matrix is scaled by a power of two to entries
//! near 1, which changes no rounding and keeps float in range.
class RowGeometry {
public:
    RowGeometry(const glm::dmat3& toSource, int y, int x) {
        double largest = 0; // cv::norm(NORM_INF)
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) largest = std::max(largest, std::abs(toSource[c][r]));
        int e;
        std::frexp(largest, &e);
        const glm::dmat3 M = toSource * std::ldexp(1.0, -e);
        const auto H = [&](int r, int c) { return M[c][r]; };
        const double cx = H(0, 1) * y + H(0, 2), cy = H(1, 1) * y + H(1, 2), cz = H(2, 1) * y + H(2, 2);
        const v_float64x2 X = v_setall_f64(x) + v_float64x2(0.0, 1.0);
        hx_ = v_setall_f64(cx) + X * v_setall_f64(H(0, 0));
        hy_ = v_setall_f64(cy) + X * v_setall_f64(H(1, 0));
        hz_ = v_setall_f64(cz) + X * v_setall_f64(H(2, 0));
        dx_ = v_setall_f64(2 * H(0, 0)), dy_ = v_setall_f64(2 * H(1, 0)), dz_ = v_setall_f64(2 * H(2, 0));
        const double ax = H(0, 0) * cz - cx * H(2, 0), ay = H(1, 0) * cz - cy * H(2, 0);
        dx2_ = v_setall_f32((float)(ax * ax + ay * ay));
        // The numerator of d(u, v)/dY is b0 + X b1.
        b0x_ = v_setall_f32((float)(H(0, 1) * cz - cx * H(2, 1)));
        b0y_ = v_setall_f32((float)(H(1, 1) * cz - cy * H(2, 1)));
        b1x_ = v_setall_f32((float)(H(0, 1) * H(2, 0) - H(0, 0) * H(2, 1)));
        b1y_ = v_setall_f32((float)(H(1, 1) * H(2, 0) - H(1, 0) * H(2, 1)));
        X_ = v_setall_f32((float)x) + v_float32x4(0.f, 1.f, 2.f, 3.f);
    }

    //! The next four pixels.
    void next(v_float32x4& u, v_float32x4& v, v_float32x4& lambda) {
        const v_float64x2 hx1 = hx_ + dx_, hy1 = hy_ + dy_, hz1 = hz_ + dz_;
        const v_float64x2 r0 = v_setall_f64(1.0) / hz_, r1 = v_setall_f64(1.0) / hz1;
        u = v_cvt_f32(hx_ * r0, hx1 * r1);
        v = v_cvt_f32(hy_ * r0, hy1 * r1);
        hx_ = hx1 + dx_, hy_ = hy1 + dy_, hz_ = hz1 + dz_;
        const v_float32x4 bx = b0x_ + X_ * b1x_, by = b0y_ + X_ * b1y_;
        X_ += v_setall_f32(4.f);
        const v_float32x4 rz = v_cvt_f32(r0, r1), rz2 = rz * rz;
        // Divided by h.z^2 twice, so that the intermediate, rho^2 h.z^2, stays
        // in range wherever rho^2 does.
        const v_float32x4 rho2 = v_max(dx2_, bx * bx + by * by) * rz2 * rz2;
        // The floor keeps log2 on normal numbers; any lambda <= 0 magnifies.
        lambda = v_setall_f32(0.5f) * log2Approx(v_max(rho2, v_setall_f32(1e-30f)));
    }

private:
    v_float64x2 hx_, hy_, hz_;          //!< h of the next two pixels
    v_float64x2 dx_, dy_, dz_;          //!< h's change over two pixels
    v_float32x4 dx2_;                   //!< |numerator of d(u, v)/dX|^2
    v_float32x4 b0x_, b0y_, b1x_, b1y_; //!< numerator of d(u, v)/dY: b0 + X b1
    v_float32x4 X_;                     //!< the four pixels' columns
};

//! TrilinearFilter::sample over runs of a row, for 8-bit texels.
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
        // an extent of 0 sends every pixel to the reference.
        const Mat& base = tex.level(0);
        const bool exact = std::max(base.cols, base.rows) <= (1 << 24);
        width_ = exact ? (float)base.cols : 0.f;
        height_ = exact ? (float)base.rows : 0.f;
    }

    //! Pixels `xs` of row y, whose footprints under H lie inside the source,
    //! into `out`, the destination row. A pixel whose taps the kernel does not
    //! read straight from the levels' rows (near their edges, or magnified
    //! under another interpolation than INTER_LINEAR) goes to reference(u, v,
    //! lambda, pixel): TrilinearFilter::sample, saturated into the pixel. So
    //! does the run's last pixel, so that the kernel may store a 3-channel
    //! pixel as a word, whose fourth byte the next pixel overwrites.
    template <class Reference>
    void shade(const glm::dmat3& H, int y, Range xs, uchar* out, Reference&& reference) const {
        static_assert(std::is_same<T, uchar>::value, "the row kernel reads 8-bit texels");
        RowGeometry geometry(H, y, xs.start);
        // Locals, which the stores through `out` cannot alias.
        const uchar* const* data = data_.data();
        const ptrdiff_t* steps = steps_.data();
        Chunk chunk;
        for (int x0 = xs.start; x0 < xs.end; x0 += kChunk) {
            const int n = std::min(kChunk, xs.end - x0);
            for (int i = 0; i < n; i += 4) {
                v_float32x4 u, v, lambda;
                geometry.next(u, v, lambda);
                prepare(u, v, lambda, chunk, i);
            }
            if (x0 + n == xs.end) chunk.level[n - 1] = -1;
            for (int i = 0; i < n; ++i) {
                uchar* pixel = out + (x0 + i) * CN;
                const int k = chunk.level[i];
                if (k < 0) {
                    reference(chunk.u[i], chunk.v[i], chunk.lambda[i], pixel);
                    continue;
                }
                const v_int32x4 fine = taps(data[k], steps[k], chunk.fine, i);
                store(fine + taps(data[k + 1], steps[k + 1], chunk.coarse, i), pixel);
            }
        }
    }

private:
    static constexpr int kChunk = 64;
    //! The bilinear weights, each times the level's share of the blend, are
    //! integers in units of 2^-kBits: their sum is 1 to within 4 units.
    static constexpr int kBits = 14;

    //! One level's bilinear taps: the row and the byte column of the top-left
    //! texel, and the weights as int16 pairs, (w00, w01) and (w10, w11) for
    //! its two rows. The row times the level's step is taken per pixel, where
    //! the level is a scalar (SSE2 has neither a gather nor a 32-bit multiply).
    struct Taps {
        alignas(16) int row[kChunk], column[kChunk], top[kChunk], bottom[kChunk];
    };

    //! What the kernel needs of each pixel of a chunk.
    struct Chunk {
        alignas(16) float u[kChunk], v[kChunk], lambda[kChunk]; //!< for the reference
        //! The fine level, k + 1 the coarse one; -1 for the reference. A
        //! magnified pixel reads level 0 (and level 1 with weight 0).
        alignas(16) int level[kChunk];
        Taps fine, coarse;
    };

    //! TrilinearFilter::sample's choice of levels and blend, and the taps, of
    //! pixels i .. i + 3 with centres (U, V) and levels of detail `lambda`.
    void prepare(const v_float32x4& U, const v_float32x4& V, const v_float32x4& lambda, Chunk& c, int i) const {
        v_store(c.u + i, U);
        v_store(c.v + i, V);
        v_store(c.lambda + i, lambda);
        const v_float32x4 half = v_setall_f32(0.5f);
        // lambda clamped to [0, top], a NaN to 0 (max returns its second
        // operand then); k <= top - 1, so that lod = top blends fully into
        // the top. A magnified pixel, lod 0, reads level 0 at (U, V).
        const v_float32x4 lod = v_min(v_max(lambda, v_setzero_f32()), v_setall_f32((float)tex_.top()));
        const v_float32x4 kf = v_min(v_cvt_f32(v_trunc(lod)), v_setall_f32((float)std::max(tex_.top() - 1, 0)));
        const v_int32x4 k = v_trunc(kf);
        const v_float32x4 blend = lod - kf;
        // toLevel() at k and k + 1, with levelScale(k) from its exponent bits.
        const v_float32x4 scale = v_reinterpret_as_f32(v_shl<23>(v_setall_s32(127) - k));
        const v_float32x4 Uh = U + half, Vh = V + half;
        const v_float32x4 xf = Uh * scale - half, yf = Vh * scale - half;
        const v_float32x4 coarse = scale * half;
        const v_float32x4 xc = Uh * coarse - half, yc = Vh * coarse - half;
        // The taps of both levels readable: ix + 1 + kReadMargin < cols_k =
        // ceil(width 2^-k) and iy + 1 < rows_k, tested on the fine level with
        // margins that cover the coarse one (x_k+1 = x_k / 2 - 1/4), alike for
        // every channel count.
        const v_float32x4 inside = (xf >= half) &
                                   (xf < v_setall_f32(width_) * scale - v_setall_f32(2.5f + kReadMargin)) &
                                   (yf >= half) & (yf < v_setall_f32(height_) * scale - v_setall_f32(1.5f));
        const v_float32x4 linear = v_reinterpret_as_f32(v_setall_s32(linear_ ? -1 : 0));
        const v_int32x4 read = v_reinterpret_as_s32(inside & ((lambda > v_setzero_f32()) | linear));
        v_store(c.level + i, k | ~read);
        const v_float32x4 unit = v_setall_f32((float)(1 << kBits));
        weights(xf, yf, unit - blend * unit, c.fine, i);
        weights(xc, yc, blend * unit, c.coarse, i);
    }

    //! bilinear()'s weights times `share`, rounded, and the position
    //! of the taps. Where the taps are inside, x and y are positive and the
    //! truncation is the floor.
    static void weights(const v_float32x4& x, const v_float32x4& y, const v_float32x4& share, Taps& t, int i) {
        const v_int32x4 ix = v_trunc(x), iy = v_trunc(y);
        const v_float32x4 fx = x - v_cvt_f32(ix), fy = y - v_cvt_f32(iy), gx = v_setall_f32(1.f) - fx;
        const v_float32x4 top = share - fy * share, bottom = fy * share;
        v_store(t.row + i, iy);
        v_store(t.column + i, CN == 1 ? ix : CN == 2 ? ix + ix : CN == 3 ? ix + ix + ix : v_shl<2>(ix));
        v_store(t.top + i, v_round(gx * top) | v_shl<16>(v_round(fx * top)));
        v_store(t.bottom + i, v_round(gx * bottom) | v_shl<16>(v_round(fx * bottom)));
    }

    //! The two texels (ix, iy) and (ix + 1, iy) at p, in the low 8 bytes, and
    //! the two below them, in the high 8. Up to two channels the pairs' bytes
    //! are read alone; three and four read 8 bytes, which stay in the row
    //! where ix + 2 < cols_k.
    static v_uint8x16 square(const uchar* p, ptrdiff_t step) {
        if constexpr (CN <= 2) {
            unsigned top = 0, bottom = 0;
            std::memcpy(&top, p, 2 * CN);
            std::memcpy(&bottom, p + step, 2 * CN);
            return v_reinterpret_as_u8(v_uint32x4(top, 0, bottom, 0));
        } else {
            return v_load_halves(p, p + step);
        }
    }

    //! The weighted sum of pixel i's taps on the level at `data`, channel c
    //! in lane c: integers, so that every channel count adds them alike. Each
    //! row's second texel shifted under its first and zipped with it gives
    //! the pairs (t0 c0, t1 c0, t0 c1, t1 c1, ...) that v_dotprod weighs.
    static v_int32x4 taps(const uchar* data, ptrdiff_t step, const Taps& t, int i) {
        const v_uint8x16 both = square(data + (ptrdiff_t)t.row[i] * step + t.column[i], step);
        const v_uint8x16 second = v_reinterpret_as_u8(v_shr<8 * CN>(v_reinterpret_as_u64(both)));
        v_uint8x16 top, bottom;
        v_zip(both, second, top, bottom);
        const v_int16x8 wTop = v_reinterpret_as_s16(v_setall_s32(t.top[i]));
        const v_int16x8 wBottom = v_reinterpret_as_s16(v_setall_s32(t.bottom[i]));
        return v_dotprod(v_reinterpret_as_s16(v_expand_low(top)), wTop) +
               v_dotprod(v_reinterpret_as_s16(v_expand_low(bottom)), wBottom);
    }

    //! The sum rounded to texels and saturated, into the pixel (and, for
    //! three channels, the byte after it).
    static void store(const v_int32x4& sum, uchar* pixel) {
        const v_int32x4 rounded = v_shr<kBits>(sum + v_setall_s32(1 << (kBits - 1)));
        const unsigned word = v_reinterpret_as_u32(v_pack_u(v_pack(rounded, rounded), v_setzero_s16())).get0();
        std::memcpy(pixel, &word, CN == 3 ? 4 : CN);
    }

    const Texture<T, CN>& tex_;
    bool linear_; //!< magnification is INTER_LINEAR, which the kernel reads itself
    std::vector<const uchar*> data_; //!< each level's first row
    std::vector<ptrdiff_t> steps_;   //!< and its bytes per row
    float width_, height_;           //!< level 0's extent
};

MIPWARP_SIMD_END

#endif
