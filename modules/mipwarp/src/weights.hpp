// FILTER_GAUSSIAN's distance weights tabulated outside the pixel loops (the
// paper's look-up table, Sec. 2.3, in place of exp per texel): once per
// process for the default alpha, once per call for another (filter_setup.hpp).
// FILTER_EWA needs no table: its Gaussian is a polynomial (pixel_ellipse.hpp's
// expMinus2).
#ifndef MIPWARP_WEIGHTS_HPP
#define MIPWARP_WEIGHTS_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

//! A profile w(t) for t in [0, 1], sampled at kSize + 1 points.
class WeightTable {
public:
    static constexpr int kSize = 256;

    //! Eq. 3: W = exp(-a d), d the normalised distance of Eqs. 4-5.
    static WeightTable exponential(float a) {
        WeightTable t;
        for (int i = 0; i <= kSize; ++i) t.w_[i] = std::exp(-a * (float)i / kSize);
        return t;
    }
    //! True for a constant 1, exp(-0 d): weights need no distance.
    bool flat() const { return w_[0] == 1.0f && w_[kSize] == 1.0f; }

    //! w(t) for t in [0, 1] (callers clamp).
    float operator()(float t) const { return w_[(int)(t * kSize + 0.5f)]; }

private:
    float w_[kSize + 1];
};

} // namespace mipwarp
} // namespace cv

#endif
