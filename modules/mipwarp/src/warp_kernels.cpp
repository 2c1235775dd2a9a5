// The kernels' build: the row driver and the filters instantiated for every
// type, channel count and filter, compiled once per instruction set
// (simd_build.hpp), and chooseKernels, which picks the build.
#include "kernel_builds.hpp"

#include "filter_ewa.hpp"
#include "filter_gaussian.hpp"
#include "filter_trilinear.hpp"
#include "warp_rows.hpp"

namespace cv {
namespace mipwarp {
namespace MIPWARP_SIMD {
namespace {

template <typename T, int CN>
void runTyped(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
              const Scalar& borderValue, const FilterSetup& setup) {
    const Texture<T, CN> tex(pyramid, borderMode, borderValue);
    const Range rows(0, dst.rows);
    const double stripes = std::max(1.0, dst.total() / 16384.0);
    switch (setup.params.filter) {
    case FILTER_TRILINEAR:
        parallel_for_(rows, WarpRows<T, CN, TrilinearFilter>(tex, setup, footprints, dst), stripes);
        break;
    case FILTER_EWA:
        parallel_for_(rows, WarpRows<T, CN, EwaFilter>(tex, setup, footprints, dst), stripes);
        break;
    default:
        parallel_for_(rows, WarpRows<T, CN, GaussianFilter>(tex, setup, footprints, dst), stripes);
        break;
    }
}

template <typename T>
void runDepth(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
              const Scalar& borderValue, const FilterSetup& setup) {
    switch (dst.channels()) {
    case 1: return runTyped<T, 1>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case 2: return runTyped<T, 2>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case 3: return runTyped<T, 3>(pyramid, footprints, dst, borderMode, borderValue, setup);
    default: return runTyped<T, 4>(pyramid, footprints, dst, borderMode, borderValue, setup);
    }
}

} // namespace

//! This build's RunWarp: one dispatch on depth, channels and filter per call.
void runWarp(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
             const Scalar& borderValue, const FilterSetup& setup) {
    switch (dst.depth()) {
    case CV_8U: return runDepth<uchar>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case CV_16U: return runDepth<ushort>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case CV_16S: return runDepth<short>(pyramid, footprints, dst, borderMode, borderValue, setup);
    case CV_32F: return runDepth<float>(pyramid, footprints, dst, borderMode, borderValue, setup);
    default: return runDepth<double>(pyramid, footprints, dst, borderMode, borderValue, setup);
    }
}

} // namespace MIPWARP_SIMD

// Compiled once, after every build (HWY_ONCE with Highway): the one function
// that picks a build, here from the only one.
KernelBuild chooseKernels() { return KernelBuild{"baseline", &MIPWARP_SIMD::runWarp}; }

} // namespace mipwarp
} // namespace cv
