// Random footprints, and every build's block kernel against its per-texel row
// scan on them (test_fast_paths.cpp, test_smooth.cpp).
#ifndef MIPWARP_TEST_RANDOM_FOOTPRINTS_HPP
#define MIPWARP_TEST_RANDOM_FOOTPRINTS_HPP

#include "filter_setup.hpp"
#include "kernel_builds.hpp"
#include "quad.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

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

//! n footprints of randomFootprint.
inline std::vector<cv::mipwarp::Quad> randomFootprints(cv::RNG& rng, int n, float jitter) {
    std::vector<cv::mipwarp::Quad> footprints(n);
    for (cv::mipwarp::Quad& q : footprints) q = randomFootprint(rng, jitter);
    return footprints;
}

//! On each build this CPU runs (its probes), the block kernel and the row
//! scan of setup.params.filter (FILTER_GAUSSIAN, FILTER_EWA) on the
//! footprints: the build's name and the largest difference of a channel.
inline std::vector<std::pair<std::string, float>> blocksAgainstRows(const cv::mipwarp::Mipmap& pyramid,
                                                                    const cv::mipwarp::FilterSetup& setup,
                                                                    const std::vector<cv::mipwarp::Quad>& footprints) {
    const size_t n = footprints.size() * CV_MAT_CN(pyramid.type());
    std::vector<float> blocks(n), rows(n);
    std::vector<std::pair<std::string, float>> largest;
    for (const cv::mipwarp::KernelBuild& build : cv::mipwarp::kernelBuilds()) {
        if (!build.supported) continue;
        build.probes->blocksAndRows(pyramid, setup, footprints.data(), (int)footprints.size(), blocks.data(),
                                    rows.data());
        float d = 0;
        for (size_t i = 0; i < n; ++i) d = std::max(d, std::abs(blocks[i] - rows[i]));
        largest.emplace_back(build.name, d);
    }
    return largest;
}

} // namespace mipwarp_test

#endif
