// The seam between the dispatcher (render.cpp), compiled once, and the
// kernels' builds (warp_kernels.cpp), compiled once per instruction set.
#ifndef MIPWARP_KERNEL_BUILDS_HPP
#define MIPWARP_KERNEL_BUILDS_HPP

#include "precomp.hpp"

#include <vector>

namespace cv {
namespace mipwarp {

class FootprintSource;
struct FilterSetup;

//! Fills `dst` (of the pyramid's type, 1 to 4 channels) through `footprints`.
using RunWarp = void (*)(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
                         const Scalar& borderValue, const FilterSetup& setup);

struct KernelBuild {
    const char* name; //!< Highway's name of its instruction set: EMU128, SSE4, AVX2, AVX3
    RunWarp runWarp;
    bool supported; //!< this CPU runs it, as cv::checkHardwareSupport says (OPENCV_CPU_DISABLE turns it off)
};

//! Every build compiled in, best first, the last one (EMU128) run by any CPU:
//! the tests run each one this CPU supports.
const std::vector<KernelBuild>& kernelBuilds();

//! The best build this CPU supports, chosen once per call; where the
//! environment variable MIPWARP_KERNELS names a build (MIPWARP_KERNELS=SSE4,
//! for tests and benchmarks), the best one from it down.
KernelBuild chooseKernels();

} // namespace mipwarp
} // namespace cv

#endif
