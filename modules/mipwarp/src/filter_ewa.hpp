// FILTER_EWA: Heckbert's elliptical weighted average (1989), the in-library
// quality reference. The pixel's circle of radius 1 maps through the Jacobian
// to an ellipse; its squared radii grow by one texel^2 (the unit-texel clamp,
// so that the ellipse never falls between texel centres) and texels inside are
// weighted by exp(-2 r^2). The level keeps the minor radius at one to two
// texels, and the anisotropy is capped, which bounds the texels per pixel;
// the two levels around it are blended as pbrt does.
#ifndef MIPWARP_FILTER_EWA_HPP
#define MIPWARP_FILTER_EWA_HPP

#include "filter_setup.hpp"
#include "footprint.hpp"
#include "texture.hpp"

namespace cv {
namespace mipwarp {

template <typename T, int CN>
class EwaFilter {
public:
    using WT = WorkType<T>;
    static constexpr bool kHandover = true;
    static constexpr float kMaxAnisotropy = 16.0f;
    static constexpr float kMaxSide = 4.0f * kMaxAnisotropy; //!< longest side scanned texel by texel

    EwaFilter(const Texture<T, CN>& tex, const FilterSetup& setup) : tex_(tex), weights_(setup.ewaWeights) {}

    void apply(const Quad& q, WT* out) const {
        // Principal axes of J J^T, the ellipse that the unit circle maps to.
        const glm::mat2 J = quadJacobian(q);
        const float sxx = J[0].x * J[0].x + J[1].x * J[1].x;
        const float sxy = J[0].x * J[0].y + J[1].x * J[1].y;
        const float syy = J[0].y * J[0].y + J[1].y * J[1].y;
        const float mid = 0.5f * (sxx + syy), dev = std::hypot(0.5f * (sxx - syy), sxy);
        const float major = std::sqrt(mid + dev);
        const float minor = std::max(std::sqrt(std::max(mid - dev, 0.0f)), major / kMaxAnisotropy);
        const float angle = 0.5f * std::atan2(2.0f * sxy, sxx - syy);
        const Ellipse0 e{q.centre, std::cos(angle), std::sin(angle), major, minor};

        const float lambda = std::min(std::log2(std::max(minor, 1e-30f)), (float)tex_.top());
        if (!(lambda > 0)) return atLevel(e, 0, out);
        const int k = std::min((int)lambda, tex_.top() - 1);
        const float f = lambda - (float)k;
        WT fine[CN], coarse[CN];
        atLevel(e, k, fine);
        atLevel(e, k + 1, coarse);
        for (int c = 0; c < CN; ++c) out[c] = fine[c] + (WT)f * (coarse[c] - fine[c]);
    }

private:
    struct Ellipse0 {
        glm::vec2 centre;
        float cosA, sinA, major, minor; //!< axes in level-0 texels
    };

    void atLevel(const Ellipse0& e, int k, WT* out) const {
        const float s = levelScale(k);
        const float r1sq = e.major * e.major * s * s + 1.0f, r2sq = e.minor * e.minor * s * s + 1.0f;
        const float cc = e.cosA * e.cosA, ss = e.sinA * e.sinA, cs = e.cosA * e.sinA;
        // Conic Q(du, dv) = A du^2 + B du dv + C dv^2, equal to 1 on the ellipse.
        const float A = cc / r1sq + ss / r2sq, B = 2.0f * cs * (1.0f / r1sq - 1.0f / r2sq);
        const float C = ss / r1sq + cc / r2sq;
        const float halfW = std::sqrt(r1sq * cc + r2sq * ss), halfH = std::sqrt(r1sq * ss + r2sq * cc);
        const glm::vec2 c = (e.centre + 0.5f) * s - 0.5f;
        const int stride = std::max(1, (int)std::ceil(2.0f * std::max(halfW, halfH) / kMaxSide));

        Accumulator<T, CN> acc;
        const int j1 = (int)std::floor(c.y + halfH);
        for (int j = (int)std::ceil(c.y - halfH); j <= j1; j += stride) {
            const float dv = (float)j - c.y;
            // Row span: the roots of A du^2 + (B dv) du + (C dv^2 - 1) = 0.
            const float disc = B * B * dv * dv - 4.0f * A * (C * dv * dv - 1.0f);
            if (!(disc > 0)) continue;
            const float root = std::sqrt(disc), mid = -B * dv;
            const int i0 = (int)std::ceil(c.x + (mid - root) / (2.0f * A));
            const int i1 = (int)std::floor(c.x + (mid + root) / (2.0f * A));
            tex_.scanRow(k, j, i0, i1, stride, [&](int i, const T* texel) {
                const float du = (float)i - c.x;
                const float r2 = A * du * du + B * du * dv + C * dv * dv;
                acc.add(texel, (WT)weights_(std::min(r2, 1.0f)));
            });
        }
        if (!(acc.total() > 0)) return tex_.bilinear(k, c.x, c.y, out);
        acc.result(tex_.borderValue(), out);
    }

    const Texture<T, CN>& tex_;
    const WeightTable& weights_;
};

} // namespace mipwarp
} // namespace cv

#endif
