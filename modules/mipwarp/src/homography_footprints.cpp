#include "homography_footprints.hpp"

namespace cv {
namespace mipwarp {
namespace {

struct Projected {
    glm::dvec2 p;
    bool valid; //!< in front of the line at infinity
};

inline Projected project(const glm::dvec3& h) {
    if (!(h.z > 0)) return {glm::dvec2(0.0), false};
    return {glm::dvec2(h.x / h.z, h.y / h.z), true};
}

} // namespace

void HomographyFootprints::row(int y, int width, Quad* quads, uchar* status) const {
    const glm::dvec3 dx(H_(0, 0), H_(1, 0), H_(2, 0));
    const auto at = [&](double X, double Y) {
        return glm::dvec3(H_(0, 0) * X + H_(0, 1) * Y + H_(0, 2), H_(1, 0) * X + H_(1, 1) * Y + H_(1, 2),
                          H_(2, 0) * X + H_(2, 1) * Y + H_(2, 2));
    };
    const glm::dvec3 top0 = at(-0.5, y - 0.5), bottom0 = at(-0.5, y + 0.5), centre0 = at(0.0, y);

    Projected topLeft = project(top0), bottomLeft = project(bottom0);
    for (int x = 0; x < width; ++x) {
        const Projected topRight = project(top0 + (x + 1.0) * dx);
        const Projected bottomRight = project(bottom0 + (x + 1.0) * dx);
        const Projected centre = project(centre0 + (double)x * dx);
        const glm::dvec2 corners[4] = {topLeft.p, topRight.p, bottomRight.p, bottomLeft.p};
        const bool cornersValid = topLeft.valid && topRight.valid && bottomRight.valid && bottomLeft.valid;
        topLeft = topRight;
        bottomLeft = bottomRight;
        status[x] = centre.valid ? classifier_.classify(centre.p, corners, cornersValid, quads[x]) : classifier_.lost();
    }
}

} // namespace mipwarp
} // namespace cv
