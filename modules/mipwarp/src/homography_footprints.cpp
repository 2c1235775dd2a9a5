#include "homography_footprints.hpp"

namespace cv {
namespace mipwarp {
namespace {

//! Points x0 + i (i < n) of a destination line projected into the source,
//! h = h0 + x dx, valid where h.z > 0 (an invalid point's position is never
//! used); a loop the compiler vectorises.
constexpr int kChunk = 64;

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
    glm::dvec2 at(int i) const { return glm::dvec2(u[i], v[i]); }
    bool valid(int i) const { return w[i] > 0; }
};

} // namespace

Range HomographyFootprints::interior(int y, Range xs) const {
    // Linear constraints on X solved in a box kSlack smaller, then the run's
    // four outer corners checked, which alone decide (docs/derivations.md).
    constexpr double kMargin = 0.5, kSlack = 0.5;
    const Range none(xs.start, xs.start);
    glm::dvec2 lo, hi, solveLo, solveHi;
    if (xs.empty() || !classifier_.interiorBox(kMargin, lo, hi) ||
        !classifier_.interiorBox(kMargin + kSlack, solveLo, solveHi))
        return none;
    const glm::dvec3 dx = H_[0];
    double first = xs.start, last = xs.end - 1; // pixel x needs x - 1/2 and x + 1/2 in the run of X
    const auto require = [&](double a, double b) {
        if (b > 0) first = std::max(first, std::ceil(-a / b + 0.5));
        else if (b < 0) last = std::min(last, std::floor(-a / b - 0.5));
        else if (!(a >= 0)) last = -HUGE_VAL;
    };
    for (const double Y : {y - 0.5, y + 0.5}) {
        const glm::dvec3 h = project(0.0, Y);
        require(h.z, dx.z);
        require(h.x - solveLo.x * h.z, dx.x - solveLo.x * dx.z);
        require(solveHi.x * h.z - h.x, solveHi.x * dx.z - dx.x);
        require(h.y - solveLo.y * h.z, dx.y - solveLo.y * dx.z);
        require(solveHi.y * h.z - h.y, solveHi.y * dx.z - dx.y);
    }
    if (!(first <= last)) return none;
    const Range run((int)first, (int)last + 1);
    for (const double X : {run.start - 0.5, run.end - 0.5})
        for (const double Y : {y - 0.5, y + 0.5}) {
            const glm::dvec3 h = project(X, Y);
            const double u = h.x / h.z, v = h.y / h.z;
            if (!(h.z > 0 && u >= lo.x && u <= hi.x && v >= lo.y && v <= hi.y)) return none;
        }
    return run;
}

SourceRun HomographyFootprints::nearSource(int y, Range xs) const {
    SourceRun run{xs, FOOTPRINT_FILTER};
    glm::dvec2 lo, hi;
    double reach;
    bool corners;
    if (xs.empty() || !classifier_.outsideDecides(run.outside, reach, corners, lo, hi)) return run;
    // Each of the pixel's points (its corners, or its centre) at
    // p = (x + s, y + t), |s|, |t| <= e; h(p) = h0 + x dx + t dy.
    const double e = corners ? 0.5 : 0.0;
    const glm::dvec3 dx = H_[0], dy = H_[1], h0 = project(0.0, y);
    // The least of a0 + ax (x + s) + ay t over pixel x's points.
    const auto lowest = [e](double a0, double ax, double ay, double x) {
        return a0 + ax * x - e * (std::abs(ax) + std::abs(ay));
    };
    // In front (w > 0) at every point of the row's pixels, or nothing is known.
    if (!(lowest(h0.z, dx.z, dy.z, xs.start) > 0 && lowest(h0.z, dx.z, dy.z, xs.end - 1) > 0)) return run;
    // Beyond the side u < b (sign +1) or u > b (sign -1) at every point:
    // sign (b w - u) > 0 there; the pixels that may not be lie on a half-line.
    double first = xs.start, last = xs.end - 1;
    for (int axis = 0; axis < 2; ++axis)
        for (const double sign : {1.0, -1.0}) {
            const double b = sign > 0 ? lo[axis] - reach : hi[axis] + reach;
            const double a0 = sign * (b * h0.z - h0[axis]), ax = sign * (b * dx.z - dx[axis]),
                         ay = sign * (b * dy.z - dy[axis]);
            // lowest(x) > 0 means beyond: the pixels that may not keep ax x <= rest.
            const double rest = -lowest(a0, ax, ay, 0.0);
            if (ax > 0) last = std::min(last, std::floor(rest / ax));
            else if (ax < 0) first = std::max(first, std::ceil(rest / ax));
            else if (rest < 0) last = -HUGE_VAL;
        }
    run.xs = first <= last ? Range((int)first, (int)last + 1) : Range(xs.start, xs.start);
    return run;
}

template <typename R>
void HomographyFootprints::rows(int y, Range xs, Quad_<R>* quads, uchar* status) const {
    const glm::dvec3 dx = H_[0];
    const glm::dvec3 top0 = project(-0.5, y - 0.5), bottom0 = project(-0.5, y + 0.5), centre0 = project(0.0, y);
    const Range inside = interior(y, xs);

    // Chunks of the row: pixel x has the corners x and x + 1 of the top and
    // bottom lines (at x - 1/2 and x + 1/2), shared with its neighbours.
    ProjectedLine top, bottom, centres;
    for (int x0 = xs.start; x0 < xs.end; x0 += kChunk) {
        const int n = std::min(kChunk, xs.end - x0);
        top.project(top0, dx, x0, n + 1);
        bottom.project(bottom0, dx, x0, n + 1);
        centres.project(centre0, dx, x0, n);
        for (int i = 0; i < n; ++i) {
            const int x = x0 + i;
            if (!centres.valid(i)) {
                status[x] = classifier_.lost();
                continue;
            }
            const glm::dvec2 corners[4] = {top.at(i), top.at(i + 1), bottom.at(i + 1), bottom.at(i)};
            if (x >= inside.start && x < inside.end) {
                // What classify() stores for a footprint in the interior box.
                quads[x].centre = Vec2<R>(centres.at(i));
                for (int c = 0; c < 4; ++c) quads[x].p[c] = Vec2<R>(corners[c]);
                status[x] = FOOTPRINT_FILTER;
                continue;
            }
            const bool cornersValid = top.valid(i) && top.valid(i + 1) && bottom.valid(i + 1) && bottom.valid(i);
            status[x] = classifier_.classify(centres.at(i), corners, cornersValid, quads[x]);
        }
    }
}

bool HomographyFootprints::sameFootprint(Quad_<double>& q) const {
    if (H_[0].z != 0 || H_[1].z != 0 || !(H_[2].z != 0)) return false; // w varies, or is 0
    const auto at = [&](double X, double Y) {
        const glm::dvec3 h = project(X, Y);
        return Vec2<double>(h.x / h.z, h.y / h.z);
    };
    q.centre = at(0, 0);
    q.p[0] = at(-0.5, -0.5), q.p[1] = at(0.5, -0.5), q.p[2] = at(0.5, 0.5), q.p[3] = at(-0.5, 0.5);
    return true;
}

template void HomographyFootprints::rows(int, Range, Quad_<float>*, uchar*) const;
template void HomographyFootprints::rows(int, Range, Quad_<double>*, uchar*) const;

} // namespace mipwarp
} // namespace cv
