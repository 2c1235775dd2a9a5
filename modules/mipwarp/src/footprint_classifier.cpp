#include "footprint_classifier.hpp"

namespace cv {
namespace mipwarp {
namespace {

//! Beyond this many texels a footprint counts as unbounded.
constexpr double kFar = 4194304.0;
//! Texels that a reconstruction kernel reaches beyond its centre (Lanczos-4).
constexpr double kKernelReach = 4.0;

//! The period of the source along an axis of n pixels under a border mode, or
//! 0 where the border does not repeat.
inline double borderPeriod(int n, int mode) {
    switch (mode) {
    case BORDER_WRAP: return n;
    case BORDER_REFLECT: return 2.0 * n;
    case BORDER_REFLECT_101: return n > 1 ? 2.0 * n - 2 : 1.0;
    default: return 0.0;
    }
}

//! The whole number of periods by which a centre `c` past the edges
//! [-1/2, size - 1/2) of the source moves nearest to them: none inside, and
//! none within half a period of them, so that a footprint past an edge reads
//! the levels' margins (padded_levels.hpp), which a coarse level's own texels
//! moved by a period are not where the period is no multiple of 2^k. The
//! footprint moves by it in double precision before it is stored as float.
inline double periodicShift(double c, double period, double size) {
    if (!(period > 0)) return 0.0;
    const double past = c < -0.5 ? c + 0.5 : c >= size - 0.5 ? c - (size - 0.5) : 0.0;
    return std::floor(past / period + 0.5) * period;
}

} // namespace

FootprintClassifier::FootprintClassifier(Size srcSize, int borderMode)
    : mode_(borderMode), unbounded_(borderMode == BORDER_CONSTANT ? FOOTPRINT_BORDER : FOOTPRINT_MEAN),
      period_(borderPeriod(srcSize.width, borderMode), borderPeriod(srcSize.height, borderMode)), lo_(-0.5),
      hi_(srcSize.width - 0.5, srcSize.height - 0.5) {}

template <typename R>
uchar FootprintClassifier::classify(const glm::dvec2& centre, const glm::dvec2* corners, bool cornersValid,
                                    Quad_<R>& q) const {
    const bool inside = centre.x >= lo_.x && centre.x < hi_.x && centre.y >= lo_.y && centre.y < hi_.y;
    if (mode_ == BORDER_TRANSPARENT && !inside) return FOOTPRINT_SKIP;
    const glm::dvec2 shift(periodicShift(centre.x, period_.x, hi_.x + 0.5), periodicShift(centre.y, period_.y, hi_.y + 0.5));
    const glm::dvec2 c = centre - shift;
    bool bounded = cornersValid && std::abs(c.x) < kFar && std::abs(c.y) < kFar;
    glm::dvec2 boxLo = c, boxHi = c;
    q.centre = Vec2<R>(c);
    for (int i = 0; i < 4; ++i) {
        const glm::dvec2 p = corners[i] - shift;
        bounded = bounded && std::abs(p.x - c.x) < kFar && std::abs(p.y - c.y) < kFar;
        boxLo = glm::min(boxLo, p);
        boxHi = glm::max(boxHi, p);
        q.p[i] = Vec2<R>(p);
    }
    if (!bounded) return unbounded_;
    const bool missesSource = boxHi.x < lo_.x - kKernelReach || boxHi.y < lo_.y - kKernelReach ||
                              boxLo.x > hi_.x + kKernelReach || boxLo.y > hi_.y + kKernelReach;
    return mode_ == BORDER_CONSTANT && missesSource ? FOOTPRINT_BORDER : FOOTPRINT_FILTER;
}

template uchar FootprintClassifier::classify(const glm::dvec2&, const glm::dvec2*, bool, Quad_<float>&) const;
template uchar FootprintClassifier::classify(const glm::dvec2&, const glm::dvec2*, bool, Quad_<double>&) const;

bool FootprintClassifier::interiorBox(double margin, glm::dvec2& lo, glm::dvec2& hi) const {
    // Inside the source the periodic shift is 0 (every period is at least the
    // source's side), the centre is inside, and no corner is kFar away.
    lo = lo_ + margin;
    hi = hi_ - margin;
    return lo.x < hi.x && lo.y < hi.y && hi_.x - lo_.x < kFar && hi_.y - lo_.y < kFar;
}

bool FootprintClassifier::outsideDecides(uchar& status, double& reach, bool& cornersCount, glm::dvec2& lo,
                                         glm::dvec2& hi) const {
    lo = lo_, hi = hi_;
    cornersCount = mode_ == BORDER_CONSTANT;
    status = cornersCount ? FOOTPRINT_BORDER : FOOTPRINT_SKIP;
    reach = cornersCount ? kKernelReach : 1e-6; // a centre strictly outside, whatever its rounding
    return mode_ == BORDER_CONSTANT || mode_ == BORDER_TRANSPARENT;
}

} // namespace mipwarp
} // namespace cv
