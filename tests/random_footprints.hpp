// Random footprints for the tests that hold a vector kernel against its
// per-texel row scan (test_fast_paths.cpp, test_smooth.cpp).
#ifndef MIPWARP_TEST_RANDOM_FOOTPRINTS_HPP
#define MIPWARP_TEST_RANDOM_FOOTPRINTS_HPP

#include "quad.hpp"

#include <opencv2/core.hpp>

#include <cmath>

namespace mipwarp_test {

//! The unit square under a random Jacobian of scale 2^-1 to 2^5 (a fraction
//! of a texel to a few levels up), centred anywhere over a 131x97 texture so
//! that some footprints straddle its edges and take the row scan; each
//! corner's offset scaled by 1 +- `jitter` (0: a parallelogram, no draw).
inline cv::mipwarp::Quad randomFootprint(cv::RNG& rng, float jitter) {
    const float scale = std::exp2(rng.uniform(-1.f, 5.f));
    const glm::vec2 centre(rng.uniform(0.f, 130.f), rng.uniform(0.f, 96.f));
    const glm::mat2 J(scale * rng.uniform(-1.f, 1.f), scale * rng.uniform(-1.f, 1.f),
                      scale * rng.uniform(-1.f, 1.f), scale * rng.uniform(-1.f, 1.f));
    cv::mipwarp::Quad q;
    q.centre = centre;
    const glm::vec2 corners[4] = {{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}};
    for (int i = 0; i < 4; ++i)
        q.p[i] = centre + J * corners[i] * (jitter > 0 ? 1.0f + rng.uniform(-jitter, jitter) : 1.0f);
    return q;
}

} // namespace mipwarp_test

#endif
