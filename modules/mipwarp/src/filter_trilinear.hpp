// FILTER_TRILINEAR: the classic MIPmap (Williams 1983) the paper compares
// against: bilinear reads on the two levels around lambda = log2(rho), rho the
// longer of the Jacobian's two columns (as OpenGL does), blended linearly.
// apply() and sample() are the reference; 8-bit images under a homography take
// TrilinearRows (trilinear_rows.hpp) where the footprints lie inside the source.
#ifndef MIPWARP_FILTER_TRILINEAR_HPP
#define MIPWARP_FILTER_TRILINEAR_HPP

#include "filter_setup.hpp"
#include "footprint.hpp"
#include "texture.hpp"
#include "trilinear_rows.hpp"

namespace cv {
namespace mipwarp {

template <typename T, int CN>
class TrilinearFilter {
public:
    using WT = WorkType<T>;
    using R = WT; //!< the geometry's precision
    //! lambda <= 0 is magnification, which the filter itself hands to interpolation.
    static constexpr bool kHandover = false;
    //! 8-bit images have a row kernel for the interior of a homography (shadeRow).
    static constexpr bool kRowKernel = std::is_same<T, uchar>::value;

    TrilinearFilter(const Texture<T, CN>& tex, const FilterSetup& setup)
        : tex_(tex), interpolation_(setup.interpolation), rows_(tex, setup.interpolation) {}

    void apply(const Quad_<R>& q, WT* out) const {
        const auto J = quadJacobian(q);
        const R rho = std::max(glm::length(J[0]), glm::length(J[1]));
        sample(q.centre.x, q.centre.y, std::log2(std::max(rho, R(1e-30))), out);
    }

    //! The filter at level-0 point (x, y) for level of detail `lambda`, which
    //! is clamped to the pyramid's top here.
    void sample(R x, R y, R lambda, WT* out) const {
        lambda = std::min(lambda, (R)tex_.top());
        if (!(lambda > 0)) return tex_.interpolate(interpolation_, x, y, out);
        const int k = std::min((int)lambda, tex_.top() - 1);
        const R f = lambda - (R)k;
        WT fine[CN], coarse[CN];
        tex_.bilinear(k, toLevel(x, k), toLevel(y, k), fine);
        tex_.bilinear(k + 1, toLevel(x, k + 1), toLevel(y, k + 1), coarse);
        for (int c = 0; c < CN; ++c) out[c] = fine[c] + (WT)f * (coarse[c] - fine[c]);
    }

    //! Pixels `xs` of row y, whose footprints under `toSource` lie inside the
    //! source (FootprintSource::interior), into the destination row `out`.
    void shadeRow(const Matx33d& toSource, int y, Range xs, T* out) const {
        rows_.shade(toSource, y, xs, out, [this](float u, float v, float lambda, T* pixel) {
            WT value[CN];
            sample(u, v, lambda, value);
            for (int c = 0; c < CN; ++c) pixel[c] = saturate_cast<T>(value[c]);
        });
    }

private:
    const Texture<T, CN>& tex_;
    int interpolation_;
    TrilinearRows<T, CN> rows_;
};

} // namespace mipwarp
} // namespace cv

#endif
