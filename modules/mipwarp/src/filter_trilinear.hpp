// FILTER_TRILINEAR: the classic MIPmap (Williams 1983) the paper compares
// against: bilinear reads on the two levels around lambda = log2(rho), rho the
// longer of the Jacobian's two columns (as OpenGL does), blended linearly.
#ifndef MIPWARP_FILTER_TRILINEAR_HPP
#define MIPWARP_FILTER_TRILINEAR_HPP

#include "filter_setup.hpp"
#include "footprint.hpp"
#include "texture.hpp"

namespace cv {
namespace mipwarp {

template <typename T, int CN>
class TrilinearFilter {
public:
    using WT = WorkType<T>;
    //! lambda <= 0 is magnification, which the filter itself hands to interpolation.
    static constexpr bool kHandover = false;

    TrilinearFilter(const Texture<T, CN>& tex, const FilterSetup& setup)
        : tex_(tex), interpolation_(setup.interpolation) {}

    void apply(const Quad& q, WT* out) const {
        const glm::mat2 J = quadJacobian(q);
        const float rho = std::max(glm::length(J[0]), glm::length(J[1]));
        const float lambda = std::min(std::log2(std::max(rho, 1e-30f)), (float)tex_.top());
        if (!(lambda > 0)) return tex_.interpolate(interpolation_, q.centre.x, q.centre.y, out);
        const int k = std::min((int)lambda, tex_.top() - 1);
        const float f = lambda - (float)k;
        WT fine[CN], coarse[CN];
        tex_.bilinear(k, toLevel(q.centre.x, k), toLevel(q.centre.y, k), fine);
        tex_.bilinear(k + 1, toLevel(q.centre.x, k + 1), toLevel(q.centre.y, k + 1), coarse);
        for (int c = 0; c < CN; ++c) out[c] = fine[c] + (WT)f * (coarse[c] - fine[c]);
    }

private:
    const Texture<T, CN>& tex_;
    int interpolation_;
};

} // namespace mipwarp
} // namespace cv

#endif
