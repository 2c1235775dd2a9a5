#include "homography_footprints.hpp"

namespace cv {
namespace mipwarp {
namespace {

//! Points of a line of the destination, x0 + i for i < n, projected into the
//! source: homogeneous h = h0 + x dx, then (h.x / h.z, h.y / h.z), valid where
//! h.z > 0 (in front of the line at infinity). Plain loops over arrays, which
//! the compiler vectorises; an invalid point keeps whatever the division gave,
//! since it marks its footprint unbounded before its position is used.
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

void HomographyFootprints::row(int y, int width, Quad* quads, uchar* status) const {
    const glm::dvec3 dx(H_(0, 0), H_(1, 0), H_(2, 0));
    const auto at = [&](double X, double Y) {
        return glm::dvec3(H_(0, 0) * X + H_(0, 1) * Y + H_(0, 2), H_(1, 0) * X + H_(1, 1) * Y + H_(1, 2),
                          H_(2, 0) * X + H_(2, 1) * Y + H_(2, 2));
    };
    const glm::dvec3 top0 = at(-0.5, y - 0.5), bottom0 = at(-0.5, y + 0.5), centre0 = at(0.0, y);

    // Chunks of the row: pixel x has the corners x and x + 1 of the top and
    // bottom lines (at x - 1/2 and x + 1/2), shared with its neighbours.
    ProjectedLine top, bottom, centres;
    for (int x0 = 0; x0 < width; x0 += kChunk) {
        const int n = std::min(kChunk, width - x0);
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
            const bool cornersValid = top.valid(i) && top.valid(i + 1) && bottom.valid(i + 1) && bottom.valid(i);
            status[x] = classifier_.classify(centres.at(i), corners, cornersValid, quads[x]);
        }
    }
}

} // namespace mipwarp
} // namespace cv
