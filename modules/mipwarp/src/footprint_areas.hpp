// The footprint areas of a homography in closed form, to find the pixels that
// no filter touches without projecting a single footprint. Pixel (X, Y)'s quad
// is its unit square mapped through H, a straight-edged quad of area
// |det H| / w^3 integrated over the square, w = h2 . (X, Y, 1) linear
// (docs/derivations.md), so it lies between |det H| / wmax^3 and
// |det H| / wmin^3, the extremes of w at the square's corners.
#ifndef MIPWARP_FOOTPRINT_AREAS_HPP
#define MIPWARP_FOOTPRINT_AREAS_HPP

#include "precomp.hpp"

#include <glm/mat3x3.hpp>

#include <cmath>

namespace cv {
namespace mipwarp {

//! The hand-over (WarpRows::shade, docs/quality.md): interpolation up to a
//! footprint of one texel, the filter from a side of kHandoverEnd texels,
//! linear in the side between.
constexpr float kHandoverEnd = 1.25f;

//! The filter's share of a pixel whose footprint of `area` texels lies in
//! the hand-over band (1, kHandoverEnd^2): linear in the side.
template <typename R>
R handoverShare(R area) {
    return (std::sqrt(area) - R(1)) / (R(kHandoverEnd) - R(1));
}

class FootprintAreas {
public:
    //! Areas past one texel by at most this much count as one: the hand-over
    //! blends the filter in by (sqrt(area) - 1) / 0.25, here below 2e-6.
    static constexpr double kOneTexel = 1.0 + 1e-6;

    //! `H` maps destination to source, w > 0 in front of the camera.
    explicit FootprintAreas(const glm::dmat3& H)
        : dw_(H[0].z, H[1].z), w0_(H[2].z), reach_(0.5 * (std::abs(H[0].z) + std::abs(H[1].z))),
          wOne_(std::cbrt(std::abs(glm::determinant(H)) / kOneTexel)) {}

    //! The pixels of xs on row y whose footprints hold at most kOneTexel
    //! texels for certain: those whose smallest corner w is at least wOne.
    Range atMostOneTexel(int y, Range xs) const { return wAtLeast(y, xs, wOne_ + reach_); }

    //! Whether every pixel of the rectangle `r` holds at most kOneTexel texels:
    //! w over `r`, pixel edges included, is nowhere below wOne.
    bool allAtMostOneTexel(const Rect& r) const { return wOne_ > 0 ? lowestW(r) >= wOne_ : inFront(r); }

    //! Whether w > 0 over the whole rectangle `r`, pixel edges included: no
    //! pixel of it lies at or behind the line at infinity.
    bool inFront(const Rect& r) const { return lowestW(r) > 0; }

    //! The pixels of xs on row y whose footprints may hold at most `texels`
    //! times kOneTexel^2 texels (their largest corner w reaches
    //! wOne / cbrt(texels kOneTexel)): a margin wide enough for any rounding
    //! of a quad's area in float.
    Range mayHoldAtMost(int y, Range xs, double texels) const {
        return wAtLeast(y, xs, wOne_ / std::cbrt(texels * kOneTexel) - reach_);
    }

private:
    double w(double X, double Y) const { return dw_.x * X + dw_.y * Y + w0_; }

    //! The least w over `r`, pixel edges included (w is linear: at a corner).
    double lowestW(const Rect& r) const {
        double wmin = HUGE_VAL;
        for (const double X : {r.x - 0.5, r.x + r.width - 0.5})
            for (const double Y : {r.y - 0.5, r.y + r.height - 0.5}) wmin = std::min(wmin, w(X, Y));
        return wmin;
    }

    //! The pixels of xs on row y with w(x, y) >= bound, a run since w is linear in x.
    Range wAtLeast(int y, Range xs, double bound) const {
        const double rest = bound - dw_.y * y - w0_; // dw.x * x >= rest
        double first = xs.start, last = xs.end - 1;
        if (dw_.x > 0) first = std::max(first, std::ceil(rest / dw_.x));
        else if (dw_.x < 0) last = std::min(last, std::floor(rest / dw_.x));
        else if (!(rest <= 0)) last = -HUGE_VAL;
        if (!(first <= last)) return Range(xs.start, xs.start);
        return Range((int)first, (int)last + 1);
    }

    glm::dvec2 dw_; //!< dw/dX, dw/dY
    double w0_;     //!< w at (0, 0)
    double reach_;  //!< how far w falls from a pixel's centre to its lowest corner
    double wOne_;   //!< the w at which |det H| / w^3 is kOneTexel
};

} // namespace mipwarp
} // namespace cv

#endif
