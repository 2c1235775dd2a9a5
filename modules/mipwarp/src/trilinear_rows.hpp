// FILTER_TRILINEAR's row kernel for 8-bit images under a homography. Where a
// row's footprints lie inside the source (FootprintSource::interior) the filter
// needs no quad, only each pixel's centre and level of detail, and both follow
// from the matrix. Vectorised across pixels as cv::remap is, with OpenCV's
// 128-bit universal intrinsics: the centres, lambda and bilinear taps of four
// pixels at a time, then each pixel's two levels with all its channels in one
// vector, in fixed point as cv::remap reads 8-bit images.
//
// Two things differ from the quad-based TrilinearFilter::apply, each by far
// less than a grey level (tested): lambda comes from the analytic Jacobian and
// a polynomial log2, and the eight weights of the two bilinear reads, blend
// included, are rounded to 1/16384 and summed in integers.
#ifndef MIPWARP_TRILINEAR_ROWS_HPP
#define MIPWARP_TRILINEAR_ROWS_HPP

#include "footprint.hpp"
#include "texture.hpp"

namespace cv {
namespace mipwarp {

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

//! The centres and levels of detail along row y under the destination-to-
//! source matrix H, for pixels in front of the camera. With h = H (X, y, 1)
//! and (u, v) = h.xy / h.z, the Jacobian's columns are
//!   d(u, v)/dX = (h00 h.z - h.x h20, h10 h.z - h.y h20) / h.z^2,
//!   d(u, v)/dY = (h01 h.z - h.x h21, h11 h.z - h.y h21) / h.z^2,
//! whose numerators are constant and linear in X along the row; lambda =
//! log2(rho) = log2(rho^2) / 2 with rho the longer column (the quad filter's
//! central differences of the corners approximate the same). In double where
//! the projection needs it: H is scaled by a power of two (which changes no
//! rounding) to entries near 1, so that h.z^-4 stays in range.
class RowGeometry {
public:
    RowGeometry(const Matx33d& toSource, int y) {
        int e;
        std::frexp(cv::norm(toSource, NORM_INF), &e);
        const Matx33d H = toSource * std::ldexp(1.0, -e);
        h00_ = H(0, 0), h10_ = H(1, 0), h20_ = H(2, 0);
        cx_ = H(0, 1) * y + H(0, 2), cy_ = H(1, 1) * y + H(1, 2), cz_ = H(2, 1) * y + H(2, 2);
        const double ax = H(0, 0) * cz_ - cx_ * H(2, 0), ay = H(1, 0) * cz_ - cy_ * H(2, 0);
        dx2_ = ax * ax + ay * ay;
        // |b0 + X b1|^2 as a polynomial in X.
        const double b0x = H(0, 1) * cz_ - cx_ * H(2, 1), b0y = H(1, 1) * cz_ - cy_ * H(2, 1);
        const double b1x = H(0, 1) * H(2, 0) - H(0, 0) * H(2, 1), b1y = H(1, 1) * H(2, 0) - H(1, 0) * H(2, 1);
        dy2_[0] = b0x * b0x + b0y * b0y;
        dy2_[1] = 2 * (b0x * b1x + b0y * b1y);
        dy2_[2] = b1x * b1x + b1y * b1y;
    }

    //! Pixels x .. x + 3.
    void at(int x, v_float32x4& u, v_float32x4& v, v_float32x4& lambda) const {
        v_float32x4 u0, v0, u1, v1;
        v_float64x2 r0, r1;
        pair(v_setall_f64(x) + v_float64x2(0.0, 1.0), u0, v0, r0);
        pair(v_setall_f64(x) + v_float64x2(2.0, 3.0), u1, v1, r1);
        u = v_combine_low(u0, u1);
        v = v_combine_low(v0, v1);
        // The floor keeps log2 on normal numbers; any lambda <= 0 magnifies.
        lambda = v_setall_f32(0.5f) * log2Approx(v_max(v_cvt_f32(r0, r1), v_setall_f32(1e-30f)));
    }

private:
    void pair(const v_float64x2& X, v_float32x4& u, v_float32x4& v, v_float64x2& rho2) const {
        const v_float64x2 r = v_setall_f64(1.0) / (v_setall_f64(cz_) + X * v_setall_f64(h20_));
        u = v_cvt_f32((v_setall_f64(cx_) + X * v_setall_f64(h00_)) * r);
        v = v_cvt_f32((v_setall_f64(cy_) + X * v_setall_f64(h10_)) * r);
        const v_float64x2 dy2 = (v_setall_f64(dy2_[2]) * X + v_setall_f64(dy2_[1])) * X + v_setall_f64(dy2_[0]);
        const v_float64x2 r2 = r * r;
        rho2 = v_max(v_setall_f64(dx2_), dy2) * r2 * r2;
    }

    double h00_, h10_, h20_, cx_, cy_, cz_; //!< h = (cx, cy, cz) + X (h00, h10, h20)
    double dx2_;                            //!< |numerator of d(u, v)/dX|^2
    double dy2_[3];                         //!< |numerator of d(u, v)/dY|^2, a quadratic in X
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
            steps_.push_back((int)std::min<size_t>(m.step[0], INT_MAX));
        }
        // Texel offsets are int, and beyond 2^24 texels a float no longer holds
        // every texel index exactly: an extent of 0 sends every pixel to the reference.
        const Mat& base = tex.level(0);
        const bool exact = std::max(base.cols, base.rows) <= (1 << 24) && (double)base.step[0] * base.rows < INT_MAX;
        width_ = exact ? (float)base.cols : 0.f;
        height_ = exact ? (float)base.rows : 0.f;
    }

    //! Pixels `xs` of row y, whose footprints under H lie inside the source,
    //! into `out`, the destination row. A pixel whose taps the kernel does not
    //! read straight from the levels' rows (near their edges, or magnified
    //! under another interpolation than INTER_LINEAR) goes to reference(u, v,
    //! lambda, pixel): TrilinearFilter::sample, saturated into the pixel.
    template <class Reference>
    void shade(const Matx33d& H, int y, Range xs, uchar* out, Reference&& reference) const {
        static_assert(std::is_same<T, uchar>::value, "the row kernel reads 8-bit texels");
        const RowGeometry geometry(H, y);
        Chunk chunk;
        for (int x0 = xs.start; x0 < xs.end; x0 += kChunk) {
            const int n = std::min(kChunk, xs.end - x0);
            for (int i = 0; i < n; i += 4) {
                v_float32x4 u, v, lambda;
                geometry.at(x0 + i, u, v, lambda);
                prepare(u, v, lambda, chunk, i);
            }
            for (int i = 0; i < n; ++i) {
                uchar* pixel = out + (x0 + i) * CN;
                const int k = chunk.level[i];
                if (k < 0) {
                    reference(chunk.u[i], chunk.v[i], chunk.lambda[i], pixel);
                    continue;
                }
                store(taps(k, chunk.fine, i) + taps(k + 1, chunk.coarse, i), pixel, x0 + i + 1 < xs.end);
            }
        }
    }

private:
    static constexpr int kChunk = 64;
    //! The bilinear weights, each times the level's share of the blend, are
    //! integers in units of 2^-kBits: their sum is 1 to within 4 units.
    static constexpr int kBits = 14;

    //! One level's bilinear taps: the byte offset of the top-left texel and
    //! the weights as int16 pairs, (w00, w01) and (w10, w11) for its two rows.
    struct Taps {
        alignas(16) int offset[kChunk], top[kChunk], bottom[kChunk];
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
        const int top = tex_.top();
        const v_float32x4 half = v_setall_f32(0.5f), one = v_setall_f32(1.f);
        // min(top, lambda) keeps a NaN lambda, which std::min(lambda, top) keeps too.
        const v_float32x4 lod = v_min(v_setall_f32((float)top), lambda);
        const v_float32x4 minified = lod > v_setzero_f32();
        const v_int32x4 k = v_min(v_trunc(lod), v_setall_s32(top - 1));
        const v_float32x4 blend = v_select(minified, lod - v_cvt_f32(k), v_setzero_f32());
        // toLevel() at k and k + 1, with levelScale(k) from its exponent bits;
        // a magnified pixel reads level 0 at its centre itself.
        const v_float32x4 scale = v_select(minified, v_reinterpret_as_f32(v_shl<23>(v_setall_s32(127) - k)), one);
        const v_float32x4 xf = v_select(minified, (U + half) * scale - half, U);
        const v_float32x4 yf = v_select(minified, (V + half) * scale - half, V);
        const v_float32x4 xc = (U + half) * (scale * half) - half, yc = (V + half) * (scale * half) - half;
        // The taps of both levels inside their rows, also for an 8-byte read
        // (two texels of up to 4 channels): ix + 2 < cols_k = ceil(width 2^-k)
        // and iy + 1 < rows_k. Tested on the fine level, with margins that
        // cover the coarse one (x_k+1 = x_k / 2 - 1/4), and alike for every
        // channel count, so that every one takes the same pixels.
        const v_float32x4 inside = (xf >= half) & (xf < v_setall_f32(width_) * scale - v_setall_f32(3.5f)) &
                                   (yf >= half) & (yf < v_setall_f32(height_) * scale - v_setall_f32(1.5f));
        const v_float32x4 linear = v_reinterpret_as_f32(v_setall_s32(linear_ ? -1 : 0));
        const v_int32x4 read = v_reinterpret_as_s32(inside & (minified | linear));
        const v_int32x4 level = v_select(v_reinterpret_as_s32(minified), k, v_setzero_s32());
        v_store(c.level + i, v_select(read, level, v_setall_s32(-1)));
        const v_float32x4 unit = v_setall_f32((float)(1 << kBits));
        weights(xf, yf, level, (one - blend) * unit, c.fine, i);
        weights(xc, yc, level + v_setall_s32(1), blend * unit, c.coarse, i);
    }

    //! Texture::bilinear's weights times `share`, rounded, and the offset of
    //! the taps on `level`. Where the taps are inside, x and y are positive and
    //! the truncation is the floor.
    void weights(const v_float32x4& x, const v_float32x4& y, const v_int32x4& level, const v_float32x4& share,
                 Taps& t, int i) const {
        const v_int32x4 ix = v_trunc(x), iy = v_trunc(y);
        const v_float32x4 fx = x - v_cvt_f32(ix), fy = y - v_cvt_f32(iy), gx = v_setall_f32(1.f) - fx;
        const v_float32x4 top = share - fy * share, bottom = fy * share;
        const v_int32x4 columns = CN == 1 ? ix : CN == 2 ? ix + ix : CN == 3 ? ix + ix + ix : v_shl<2>(ix);
        v_store(t.offset + i, iy * v_lut(steps_.data(), level) + columns);
        v_store(t.top + i, v_round(gx * top) | v_shl<16>(v_round(fx * top)));
        v_store(t.bottom + i, v_round(gx * bottom) | v_shl<16>(v_round(fx * bottom)));
    }

    //! The two texels (ix, iy) and (ix + 1, iy) at p as int16 pairs, channel by
    //! channel: (t0 c0, t1 c0, t0 c1, t1 c1, ...). Up to two channels the
    //! pair's bytes are read alone; three and four read 8 bytes, which stay in
    //! the row where ix + 2 < cols_k.
    static v_int16x8 pairs(const uchar* p) {
        v_uint8x16 both;
        if constexpr (CN <= 2) {
            unsigned word = 0;
            std::memcpy(&word, p, 2 * CN);
            both = v_reinterpret_as_u8(v_uint32x4(word, 0, 0, 0));
        } else {
            both = v_load_low(p);
        }
        const v_uint8x16 second = v_reinterpret_as_u8(v_shr<8 * CN>(v_reinterpret_as_u64(both)));
        v_uint8x16 zipped, unused;
        v_zip(both, second, zipped, unused);
        return v_reinterpret_as_s16(v_expand_low(zipped));
    }

    //! The weighted sum of pixel i's taps on level k, channel c in lane c:
    //! integers, so that every channel count adds them alike.
    v_int32x4 taps(int k, const Taps& t, int i) const {
        const uchar* p = data_[k] + t.offset[i];
        const v_int16x8 top = v_reinterpret_as_s16(v_setall_s32(t.top[i]));
        const v_int16x8 bottom = v_reinterpret_as_s16(v_setall_s32(t.bottom[i]));
        return v_dotprod(pairs(p), top) + v_dotprod(pairs(p + steps_[k]), bottom);
    }

    //! The sum rounded to texels and saturated, into the pixel. A 3-channel
    //! pixel followed by another of the run is stored as a word, whose fourth
    //! byte the next pixel overwrites.
    static void store(const v_int32x4& sum, uchar* pixel, bool followed) {
        const v_int32x4 rounded = v_shr<kBits>(sum + v_setall_s32(1 << (kBits - 1)));
        const unsigned word = v_reinterpret_as_u32(v_pack_u(v_pack(rounded, rounded), v_setzero_s16())).get0();
        if (CN == 4 || (CN == 3 && followed)) std::memcpy(pixel, &word, 4);
        else std::memcpy(pixel, &word, CN);
    }

    const Texture<T, CN>& tex_;
    bool linear_; //!< magnification is INTER_LINEAR, which the kernel reads itself
    std::vector<const uchar*> data_; //!< each level's first row
    std::vector<int> steps_;         //!< and its bytes per row
    float width_, height_;           //!< level 0's extent
};

} // namespace mipwarp
} // namespace cv

#endif
