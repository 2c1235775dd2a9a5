// The seam between the dispatcher (render.cpp), compiled once, and the
// kernels' builds (warp_kernels.cpp), compiled once per instruction set.
#ifndef MIPWARP_KERNEL_BUILDS_HPP
#define MIPWARP_KERNEL_BUILDS_HPP

#include "precomp.hpp"

namespace cv {
namespace mipwarp {

class FootprintSource;
struct FilterSetup;

//! Fills `dst` (of the pyramid's type, 1 to 4 channels) through `footprints`.
using RunWarp = void (*)(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
                         const Scalar& borderValue, const FilterSetup& setup);

struct KernelBuild {
    const char* name; //!< the instruction set it was compiled for
    RunWarp runWarp;
};

//! The build that this CPU runs best, chosen once per call.
KernelBuild chooseKernels();

} // namespace mipwarp
} // namespace cv

#endif
