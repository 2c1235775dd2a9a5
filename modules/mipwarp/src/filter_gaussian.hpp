// FILTER_GAUSSIAN: the paper's filter. The quad is scanned at one level, texels
// inside it are weighted by W = exp(-a d) (Eq. 3) and the sum is normalised
// (Eq. 2); d comes from the edge functions of Eqs. 4-5.
#ifndef MIPWARP_FILTER_GAUSSIAN_HPP
#define MIPWARP_FILTER_GAUSSIAN_HPP

#include "filter_setup.hpp"
#include "footprint.hpp"
#include "texture.hpp"

namespace cv {
namespace mipwarp {

//! The four edge functions of Eqs. 4-5, each divided by its value at the
//! projected centre: r_i(u, v) = E_i(u, v) / E_i,max is an affine function,
//! 1 at the centre and 0 on edge i, and the normalisation of du, dv cancels.
//! A texel is inside when every r_i >= 0, and d = 1 - min_i r_i.
struct EdgeRatios {
    float a[4], b[4], c[4]; //!< r_i(u, v) = a_i u + b_i v + c_i

    //! False for a quad too thin to have a centre away from its edges.
    bool build(const Quad& q) {
        for (int i = 0; i < 4; ++i) {
            const glm::vec2 p = q.p[i], e = q.p[(i + 1) & 3] - p;
            const float atCentre = cross(e, q.centre - p);
            if (!(std::abs(atCentre) > 1e-6f * (std::abs(e.x) + std::abs(e.y)))) return false;
            a[i] = -e.y / atCentre;
            b[i] = e.x / atCentre;
            c[i] = (e.y * p.x - e.x * p.y) / atCentre;
        }
        return true;
    }

    //! Narrows [lo, hi] to the u where row v lies inside all four edges.
    void span(float v, float& lo, float& hi) const {
        for (int i = 0; i < 4; ++i) {
            const float t = b[i] * v + c[i];
            if (a[i] > 0) lo = std::max(lo, -t / a[i]);
            else if (a[i] < 0) hi = std::min(hi, -t / a[i]);
            else if (t < 0) hi = lo - 1;
        }
    }

    float minRatio(float u, float v) const {
        float r = a[0] * u + b[0] * v + c[0];
        for (int i = 1; i < 4; ++i) r = std::min(r, a[i] * u + b[i] * v + c[i]);
        return r;
    }
};

template <typename T, int CN>
class GaussianFilter {
public:
    using WT = WorkType<T>;
    //! Below a texel per pixel the driver hands over to interpolation.
    static constexpr bool kHandover = true;

    GaussianFilter(const Texture<T, CN>& tex, const FilterSetup& setup)
        : tex_(tex), weights_(setup.distanceWeights), texels_(setup.params.texels),
          paperLod_(setup.params.lod == LOD_PAPER),
          maxSide_(std::max((float)texels_, 2.0f * std::sqrt((float)texels_))) {}

    void apply(const Quad& footprint, WT* out) const {
        const int k = std::min(std::max(level(footprint), 0), tex_.top());
        const Quad q = quadAtLevel(footprint, k);
        EdgeRatios edges;
        if (!edges.build(q)) return tex_.bilinear(k, q.centre.x, q.centre.y, out);

        // Bounded work even where the top level cannot shrink the quad enough
        // (a footprint larger than the whole texture): scan every stride-th
        // texel, so that at most maxSide_ rows of at most maxSide_ texels and
        // about 4 texels_ in all are read. Below the top level both levels of
        // detail already keep the side under maxSide_ and the area under
        // 4 texels_, and the stride is 1.
        const Box box = boundingBox(q);
        const float side = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y);
        const float byArea = std::sqrt(quadArea(q) / (4.0f * (float)texels_));
        const int stride = std::max(1, (int)std::ceil(std::max(side / maxSide_, byArea)));

        Accumulator<T, CN> acc;
        const int j1 = (int)std::floor(box.hi.y);
        for (int j = (int)std::ceil(box.lo.y); j <= j1; j += stride) {
            float lo = box.lo.x, hi = box.hi.x;
            edges.span((float)j, lo, hi);
            if (!(lo <= hi)) continue; // also keeps the casts below inside the box
            const int i0 = (int)std::ceil(lo), i1 = (int)std::floor(hi);
            tex_.scanRow(k, j, i0, i1, stride, [&](int i, const T* texel) {
                const float d = 1.0f - edges.minRatio((float)i, (float)j);
                acc.add(texel, (WT)weights_(std::min(std::max(d, 0.0f), 1.0f)));
            });
        }
        // No texel centre inside a thin quad: reconstruct at the projected centre.
        if (!(acc.total() > 0)) return tex_.bilinear(k, q.centre.x, q.centre.y, out);
        acc.result(tex_.borderValue(), out);
    }

private:
    int level(const Quad& q) const { return paperLod_ ? lodPaper(q, texels_) : lodArea(q, texels_, maxSide_); }

    const Texture<T, CN>& tex_;
    const WeightTable& weights_;
    int texels_;
    bool paperLod_;
    float maxSide_; //!< longest bounding-box side scanned texel by texel
};

} // namespace mipwarp
} // namespace cv

#endif
