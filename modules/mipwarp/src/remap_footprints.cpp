// A map gives only the source point of each pixel centre; the footprint needs
// the corners (x +- 1/2, y +- 1/2). Each corner is the mean of the four map
// entries around it, which is exact for an affine map and within a second-order
// term of any smooth one. Where the map does not continue smoothly through a
// pixel (a seam, an entry marking an invalid pixel, the map's edge), a side
// neighbour is replaced by the reflection of the opposite one through the
// centre, i.e. the one-sided difference, and a diagonal one by the
// parallelogram of the side neighbours: both exact for an affine map. With no
// usable side the footprint shrinks to the centre along that axis, and a pixel
// with none is plain interpolation, as in cv::remap.
#include "remap_footprints.hpp"

#include <limits>

namespace cv {
namespace mipwarp {
namespace {

//! A neighbour jumps when its distance to the centre exceeds kJump times the
//! opposite neighbour's plus kSlack texels. Smooth maps change their
//! derivative by a few percent from one pixel to the next; a jump below one
//! texel changes no footprint that the filter would not hand to interpolation.
constexpr double kJump = 4.0;
constexpr double kSlack = 1.0;

struct Entry {
    glm::dvec2 p;
    bool known; //!< inside the map and finite
};

inline Entry entryAt(const float* row, int x, int width) {
    if (!row || x < 0 || x >= width) return {glm::dvec2(0.0), false};
    const glm::dvec2 p(row[2 * x], row[2 * x + 1]);
    return {p, std::isfinite(p.x) && std::isfinite(p.y)};
}

inline double distance(const Entry& a, const Entry& b) {
    return a.known && b.known ? glm::length(a.p - b.p) : std::numeric_limits<double>::infinity();
}

//! Whether the side neighbours a = n(-d) and b = n(+d) continue the map through
//! the centre c. One that is unknown does not; nor one that jumps, lying much
//! farther from c than the opposite neighbour (or, at the map's edge where the
//! opposite one is missing, than the next entry beyond it, aFar = n(-2d) or
//! bFar = n(+2d)); nor either where c itself is an outlier, both neighbours far
//! from c but close to each other.
void trusted(const Entry& aFar, const Entry& a, const Entry& c, const Entry& b, const Entry& bFar, bool& aGood,
             bool& bGood) {
    const double da = distance(a, c), db = distance(b, c);
    const double aScale = b.known ? db : distance(a, aFar), bScale = a.known ? da : distance(b, bFar);
    aGood = a.known && !(da > kJump * aScale + kSlack);
    bGood = b.known && !(db > kJump * bScale + kSlack);
    if (aGood && bGood && da > kSlack && db > kSlack && kJump * distance(a, b) < da + db) aGood = bGood = false;
}

} // namespace

template <typename R>
void RemapFootprints::rows(int y, Range xs, Quad_<R>* quads, uchar* status) const {
    for (int x = xs.start; x < xs.end; ++x) {
        glm::dvec2 centre, corners[4];
        status[x] = footprint(y, x, centre, corners) ? classifier_.classify(centre, corners, true, quads[x])
                                                     : classifier_.lost();
    }
}

bool RemapFootprints::footprint(int y, int x, glm::dvec2& centre, glm::dvec2* corners) const {
    // rows[2 + dy] is map row y + dy, or null outside the map.
    const float* rows[5];
    for (int i = 0; i < 5; ++i) {
        const int r = y - 2 + i;
        rows[i] = r >= 0 && r < map_.rows ? map_.ptr<float>(r) : nullptr;
    }
    const auto at = [&](int dx, int dy) { return entryAt(rows[2 + dy], x + dx, map_.cols); };
    const Entry c = at(0, 0);
    if (!c.known) return false;
    // n[1 + dy][1 + dx] is the entry at (x + dx, y + dy), made to continue
    // the map through c.
    Entry e[3][3];
    glm::dvec2 n[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            e[i][j] = at(j - 1, i - 1);
            n[i][j] = e[i][j].p;
        }
    // An untrusted side neighbour becomes the reflection of the opposite
    // one through c (a one-sided difference), or c where both are untrusted.
    const auto bridge = [&](int dx, int dy) {
        glm::dvec2 &a = n[1 - dy][1 - dx], &b = n[1 + dy][1 + dx];
        bool aGood, bGood;
        trusted(at(-2 * dx, -2 * dy), e[1 - dy][1 - dx], c, e[1 + dy][1 + dx], at(2 * dx, 2 * dy), aGood,
                bGood);
        if (!aGood) a = bGood ? 2.0 * c.p - b : c.p;
        if (!bGood) b = aGood ? 2.0 * c.p - a : c.p;
    };
    bridge(1, 0);
    bridge(0, 1);
    // A diagonal neighbour is trusted when it lies near the parallelogram
    // of its two side neighbours (within a second-order term for a smooth
    // map) and replaced by it otherwise, which also covers the map's
    // corners, where both diagonal neighbours are missing.
    for (int i : {0, 2})
        for (int j : {0, 2}) {
            const glm::dvec2 side = n[i][1] + n[1][j] - c.p;
            const double reach = kSlack + glm::length(n[i][1] - c.p) + glm::length(n[1][j] - c.p);
            if (!(e[i][j].known && glm::length(n[i][j] - side) <= reach)) n[i][j] = side;
        }
    const glm::dvec2 m = c.p;
    centre = m;
    corners[0] = 0.25 * (n[0][0] + n[0][1] + n[1][0] + m); // (x - 1/2, y - 1/2)
    corners[1] = 0.25 * (n[0][1] + n[0][2] + m + n[1][2]); // (x + 1/2, y - 1/2)
    corners[2] = 0.25 * (m + n[1][2] + n[2][1] + n[2][2]); // (x + 1/2, y + 1/2)
    corners[3] = 0.25 * (n[1][0] + m + n[2][0] + n[2][1]); // (x - 1/2, y + 1/2)
    return true;
}

template void RemapFootprints::rows(int, Range, Quad_<float>*, uchar*) const;
template void RemapFootprints::rows(int, Range, Quad_<double>*, uchar*) const;

} // namespace mipwarp
} // namespace cv
