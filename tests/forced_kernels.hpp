// Test-only: a kernels' build forced for a scope on the calling thread, so
// that one process runs every build (the library's hook:
// capKernelsOnThisThread, kernel_builds.hpp).
#ifndef MIPWARP_TEST_FORCED_KERNELS_HPP
#define MIPWARP_TEST_FORCED_KERNELS_HPP

#include "kernel_builds.hpp"

#include <string>

namespace mipwarp_test {

//! Caps the kernels' choice at the build `name` for its lifetime, on this
//! thread; then the environment's cap (MIPWARP_KERNELS) again.
class ForcedKernels {
public:
    explicit ForcedKernels(const std::string& name) { cv::mipwarp::capKernelsOnThisThread(name.c_str()); }
    ~ForcedKernels() { cv::mipwarp::capKernelsOnThisThread(nullptr); }
    ForcedKernels(const ForcedKernels&) = delete;
    ForcedKernels& operator=(const ForcedKernels&) = delete;
};

//! The default filter's exact weights at every pixel for its lifetime, on
//! this thread (the phase tables' oracle): then the environment's choice.
class ExactFilter {
public:
    ExactFilter() { cv::mipwarp::askExactFilterOnThisThread(true); }
    ~ExactFilter() { cv::mipwarp::askExactFilterOnThisThread(false); }
    ExactFilter(const ExactFilter&) = delete;
    ExactFilter& operator=(const ExactFilter&) = delete;
};

} // namespace mipwarp_test

#endif
