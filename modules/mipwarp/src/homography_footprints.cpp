#include "homography_footprints.hpp"

namespace cv {
namespace mipwarp {
namespace {

//! Beyond this many texels a footprint counts as unbounded.
constexpr double kFar = 4194304.0;
//! Texels that a reconstruction kernel reaches beyond its centre (Lanczos-4).
constexpr double kKernelReach = 4.0;

//! Points of a line of the destination, x0 + i for i < n, projected into the
//! source: homogeneous h = h0 + x dx, then (h.x / h.z, h.y / h.z), valid where
//! h.z > 0 (in front of the line at infinity). Plain loops over arrays, which
//! the compiler vectorises; an invalid point keeps whatever the division gave,
//! since it marks its footprint unbounded before its position is used.
constexpr int kChunk = 64;

struct Projected {
    glm::dvec2 p;
    bool valid; //!< in front of the line at infinity
};

struct ProjectedLine {
    double u[kChunk + 1], v[kChunk + 1], w[kChunk + 1];

    void project(const glm::dvec3& h0, const glm::dvec3& dx, int x0, int n) {
        for (int i = 0; i < n; ++i) {
            const double X = x0 + i;
            const double hz = h0.z + X * dx.z;
            u[i] = (h0.x + X * dx.x) / hz;
            v[i] = (h0.y + X * dx.y) / hz;
            w[i] = hz;
        }
    }
    Projected at(int i) const { return {glm::dvec2(u[i], v[i]), w[i] > 0}; }
};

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

//! The whole number of periods that brings `c` into [-1/2, period - 1/2): the
//! footprint moves by it in double precision before it is stored as float.
inline double periodicShift(double c, double period) {
    return period > 0 ? std::floor((c + 0.5) / period) * period : 0.0;
}

} // namespace

void HomographyFootprints::row(int y, int width, Quad* quads, uchar* status) const {
    const glm::dvec3 dx(H_(0, 0), H_(1, 0), H_(2, 0));
    const auto at = [&](double X, double Y) {
        return glm::dvec3(H_(0, 0) * X + H_(0, 1) * Y + H_(0, 2), H_(1, 0) * X + H_(1, 1) * Y + H_(1, 2),
                          H_(2, 0) * X + H_(2, 1) * Y + H_(2, 2));
    };
    const glm::dvec3 top0 = at(-0.5, y - 0.5), bottom0 = at(-0.5, y + 0.5), centre0 = at(0.0, y);
    const int mode = borderMode_;
    const FootprintStatus unbounded = mode == BORDER_CONSTANT ? FOOTPRINT_BORDER : FOOTPRINT_MEAN;
    const glm::dvec2 period(borderPeriod(srcSize_.width, mode), borderPeriod(srcSize_.height, mode));
    const glm::dvec2 lo(-0.5), hi(srcSize_.width - 0.5, srcSize_.height - 0.5);

    // Under BORDER_CONSTANT, a footprint whose bounding box stays clear of the
    // source by more than a kernel's reach gets the border value unread.
    const auto missesSource = [&](const glm::dvec2& c, const Projected* corners, const glm::dvec2& shift) {
        glm::dvec2 boxLo = c, boxHi = c;
        for (int i = 0; i < 4; ++i) {
            boxLo = glm::min(boxLo, corners[i].p - shift);
            boxHi = glm::max(boxHi, corners[i].p - shift);
        }
        return boxHi.x < lo.x - kKernelReach || boxHi.y < lo.y - kKernelReach || boxLo.x > hi.x + kKernelReach ||
               boxLo.y > hi.y + kKernelReach;
    };
    const auto pixel = [&](const ProjectedLine& top, const ProjectedLine& bottom, const ProjectedLine& centres, int i,
                           int x) {
        const Projected centre = centres.at(i);
        const Projected corners[4] = {top.at(i), top.at(i + 1), bottom.at(i + 1), bottom.at(i)};
        const bool inside = centre.valid && centre.p.x >= lo.x && centre.p.x < hi.x && centre.p.y >= lo.y &&
                            centre.p.y < hi.y;
        if (!centre.valid) {
            // At or behind the line at infinity.
            status[x] = mode == BORDER_TRANSPARENT ? FOOTPRINT_SKIP : unbounded;
            return;
        }
        if (mode == BORDER_TRANSPARENT && !inside) {
            status[x] = FOOTPRINT_SKIP;
            return;
        }
        const glm::dvec2 shift(periodicShift(centre.p.x, period.x), periodicShift(centre.p.y, period.y));
        const glm::dvec2 c = centre.p - shift;
        // Bitwise &, not &&: every operand is cheap and safe to evaluate (an
        // invalid corner holds a meaningless but harmless number), and a chain
        // of branches costs more.
        bool bounded = (std::abs(c.x) < kFar) & (std::abs(c.y) < kFar);
        Quad& q = quads[x];
        q.centre = glm::vec2(c);
        for (int i = 0; i < 4; ++i) {
            const glm::dvec2 p = corners[i].p - shift;
            bounded &= corners[i].valid & (std::abs(p.x - c.x) < kFar) & (std::abs(p.y - c.y) < kFar);
            q.p[i] = glm::vec2(p);
        }
        if (!bounded) {
            status[x] = unbounded;
            return;
        }
        status[x] = mode == BORDER_CONSTANT && missesSource(c, corners, shift) ? FOOTPRINT_BORDER : FOOTPRINT_FILTER;
    };

    // Chunks of the row: pixel x has the corners x and x + 1 of the top and
    // bottom lines (at x - 1/2 and x + 1/2), shared with its neighbours.
    ProjectedLine top, bottom, centres;
    for (int x0 = 0; x0 < width; x0 += kChunk) {
        const int n = std::min(kChunk, width - x0);
        top.project(top0, dx, x0, n + 1);
        bottom.project(bottom0, dx, x0, n + 1);
        centres.project(centre0, dx, x0, n);
        for (int i = 0; i < n; ++i) pixel(top, bottom, centres, i, x0 + i);
    }
}

} // namespace mipwarp
} // namespace cv
