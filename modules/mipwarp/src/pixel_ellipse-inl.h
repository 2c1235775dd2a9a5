// The smooth pixel's footprint (FILTER_EWA): the disc of radius 1 px that the
// Jacobian maps to an ellipse of level-0 texels, the level it is read at, and
// its rows on that level (docs/quality.md, "The smooth mode").
#include "level_of_detail-inl.h"

#if defined(MIPWARP_PIXEL_ELLIPSE_INL_H) == defined(HWY_TARGET_TOGGLE)
#ifdef MIPWARP_PIXEL_ELLIPSE_INL_H
#undef MIPWARP_PIXEL_ELLIPSE_INL_H
#else
#define MIPWARP_PIXEL_ELLIPSE_INL_H
#endif

MIPWARP_SIMD_BEGIN

//! The ellipse J J^T of the pixel's unit disc, in level-0 texels: the points
//! d with d^T (J J^T)^-1 d <= 1 (Heckbert 1989).
template <typename R>
struct PixelEllipse {
    R xx, xy, yy;

    explicit PixelEllipse(const Quad_<R>& q) {
        const auto J = quadJacobian(q);
        xx = J[0].x * J[0].x + J[1].x * J[1].x;
        xy = J[0].x * J[0].y + J[1].x * J[1].y;
        yy = J[0].y * J[0].y + J[1].y * J[1].y;
    }

    //! The finest level whose widened ellipse, S 4^-k + w I, holds at most
    //! `texels` texels (its area pi sqrt(det)), not clamped: det(S x + w I) =
    //! D x^2 + w T x + w^2 is at most L = (texels / pi)^2 for x = 4^-k up to
    //! the positive root x*, so k = ceil(-log2(x*) / 2). The root is taken in
    //! the form without a division by D, which vanishes for a degenerate pixel.
    int level(R widening, R texels) const {
        const R D = std::max(xx * yy - xy * xy, R(0)), T = xx + yy, w = widening;
        const R L = (texels * texels) / R(CV_PI * CV_PI) - w * w;
        const R x = 2 * L / (w * T + std::sqrt(w * w * T * T + 4 * D * L));
        // ceil(log2(1 / x) / 2), as lodArea takes ceil(log2(area / M) / 2).
        return (ceilLog2(std::max((float)(R(1) / x), 1e-30f)) + 1) >> 1;
    }
};

//! A texel row's part of the ellipse: the texels [i0, i1] whose centres lie
//! inside, Q(i) = a (i - mid)^2 + qMin along it.
template <typename R>
struct EllipseRow {
    int i0, i1;
    R mid, qMin;
};

//! The pixel's ellipse on level k, widened: S_k = S 4^-k + w I, centred on
//! the pixel's centre, and Q(d) = d^T S_k^-1 d, 1 on its edge.
template <typename R>
struct LevelEllipse {
    R cx, cy;      //!< centre in level-k coordinates (toLevel)
    R a, b, c;     //!< S_k
    R det;         //!< det S_k > 0: the widening keeps it so
    R qa;          //!< Q along a row: a_Q (du - mid)^2 + qMin, a_Q = c / det
    R invC;        //!< 1 / c: Q's least value on row dv is dv^2 / c
    R slope;       //!< the row span's centre moves by b / c per row
    R widthScale;  //!< the row's half width is sqrt(c - dv^2) sqrt(det) / c
    int i0, i1, j0, j1; //!< the texels of the ellipse's bounding box

    LevelEllipse(const PixelEllipse<R>& e, const Vec2<R>& centre0, int k, R widening) {
        const R s = levelScale(k), s2 = s * s;
        cx = toLevel(centre0.x, k), cy = toLevel(centre0.y, k);
        a = e.xx * s2 + widening, b = e.xy * s2, c = e.yy * s2 + widening;
        det = a * c - b * b;
        qa = c / det;
        invC = R(1) / c;
        slope = b * invC;
        widthScale = std::sqrt(det) * invC;
        const R halfW = std::sqrt(a), halfH = std::sqrt(c);
        i0 = (int)std::ceil(cx - halfW), i1 = (int)std::floor(cx + halfW);
        j0 = (int)std::ceil(cy - halfH), j1 = (int)std::floor(cy + halfH);
    }

    //! Row j's span, within the bounding box; empty (i0 > i1) where the row
    //! misses the ellipse. From Q = qa (du - b dv / c)^2 + dv^2 / c.
    EllipseRow<R> row(int j) const {
        const R dv = (R)j - cy, rest = c - dv * dv;
        EllipseRow<R> r;
        r.mid = cx + slope * dv;
        r.qMin = dv * dv * invC;
        if (!(rest >= 0)) {
            r.i0 = 0, r.i1 = -1;
            return r;
        }
        const R half = std::sqrt(rest) * widthScale;
        r.i0 = std::max(i0, (int)std::ceil(r.mid - half));
        r.i1 = std::min(i1, (int)std::floor(r.mid + half));
        return r;
    }
};

//! exp(-2 q) for q in [0, 1] to a relative 2.6e-4: the least-squares
//! Chebyshev fit of degree 5, so that the weights vectorise without a table
//! (the normalised sum makes the scale irrelevant, the shape is the kernel's).
//! Multiplies and adds apart, as every sum of the kernels (block_sums-inl.h).
constexpr float kExpMinus2[6] = {0.99996044f, -1.99829232f, 1.98225763f, -1.25815047f, 0.51146427f, -0.1019382f};

template <typename R>
inline R expMinus2(R q) {
    R p = (R)kExpMinus2[5];
    for (int i = 4; i >= 0; --i) p = p * q + (R)kExpMinus2[i];
    return p;
}

MIPWARP_SIMD_END

#endif
