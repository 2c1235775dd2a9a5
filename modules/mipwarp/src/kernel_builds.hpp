// The seam between the dispatcher (render.cpp), compiled once, and the
// kernels' builds (warp_kernels.cpp, kernels_*.cpp), compiled once per instruction set.
#ifndef MIPWARP_KERNEL_BUILDS_HPP
#define MIPWARP_KERNEL_BUILDS_HPP

#include "precomp.hpp"
#include "quad.hpp"

#include <vector>

namespace cv {
namespace mipwarp {

class FootprintSource;
class WeightTable;
struct FilterSetup;

//! Fills `dst` (of the pyramid's type, 1 to 4 channels) through `footprints`.
using RunWarp = void (*)(const Mipmap& pyramid, const FootprintSource& footprints, Mat& dst, int borderMode,
                         const Scalar& borderValue, const FilterSetup& setup);

//! The pyramid's 2x2 mean of a row (pyramid_reduce-inl.h, kernels_pyramid.cpp): parents 0 .. n - 1
//! of `type` into `out` from their children in rows `top` and `bottom`, where
//! all four children of each cover equal areas; every build gives the same.
using ReduceRow = void (*)(int type, const uchar* top, const uchar* bottom, uchar* out, int n);

//! Test-only entries into one build's kernels: the vector kernels beside the
//! scalar references they must reproduce, so that the tests hold the
//! library's own compiled code, never a second compilation of its headers.
//! Pyramids of depth CV_8U, CV_16U or CV_32F, 1 to 4 channels, read under
//! BORDER_REPLICATE unless said; each footprint's result is CN floats.
struct KernelProbes {
    bool fusesMultiplyAdd; //!< hn::MulAdd rounds once (FMA) on this build: HWY_NATIVE_FMA

    //! FILTER_GAUSSIAN's tent-cover weights of the quad at the n texels u0,
    //! u0 + stride, ... of row v, by the vector kernel (EdgeCoverage::weightRow)
    //! into `fast` and one by one (weightRowOneByOne) into `reference`, each
    //! with room for n rounded up to 64; false where the quad has no coverage.
    bool (*coverageRow)(const Quad& q, float v, int u0, int stride, int n, const WeightTable& profile, float* fast,
                        float* reference);
    //! The block kernel (apply) and the row scan (applyByRows) of
    //! setup.params.filter, FILTER_GAUSSIAN or FILTER_EWA, on each footprint.
    void (*blocksAndRows)(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count,
                          float* blocks, float* rows);
    //! The filterRun (lanes = pixels, 8-bit pyramids) of setup.params.filter,
    //! FILTER_GAUSSIAN or FILTER_EWA, on the
    //! footprints, each with status FOOTPRINT_FILTER: values, plains and done
    //! as FilterHooks::filterRun says; and `interpolated`, the bilinear
    //! reconstruction that plains must reproduce, at every footprint's centre.
    void (*lanes)(const Mipmap& pyramid, const FilterSetup& setup, const Quad* footprints, int count, float* values,
                  float* plains, uchar* done, float* interpolated);
    //! TrilinearFilter::apply, the quad-based reference that FILTER_TRILINEAR's
    //! row kernel stands in for, and the footprint's level (lodJacobian),
    //! the texture read under `borderMode`.
    void (*trilinear)(const Mipmap& pyramid, const FilterSetup& setup, int borderMode, const Quad* footprints,
                      int count, float* values, float* lambdas);
    //! The levels of `pyramid` that a call through setup.params.filter reads
    //! (and pads) for `footprints` on a destination of `dsize`: the count
    //! runWarp's texture holds.
    int (*levelsRead)(const Mipmap& pyramid, const FootprintSource& footprints, Size dsize, const FilterSetup& setup);
};

struct KernelBuild {
    const char* name; //!< Highway's name of its target: SCALAR (the fallback), SSE4, AVX2, AVX3, NEON
    RunWarp runWarp;
    ReduceRow reduceRow; //!< for Mipmap
    bool supported; //!< this CPU runs it, as cv::checkHardwareSupport says (OPENCV_CPU_DISABLE turns it off)
    const KernelProbes* probes; //!< for the tests
};

//! Every build Highway compiled (HWY_TARGETS), best first, the last one the
//! fallback that any CPU runs (SCALAR, on x86-64 and aarch64 alike):
//! the tests run each one this CPU supports.
const std::vector<KernelBuild>& kernelBuilds();

//! The best build this CPU supports, chosen once per call, at most the
//! build that caps the choice: the one forced on this thread
//! (capKernelsOnThisThread), else the one the environment variable
//! MIPWARP_KERNELS names (MIPWARP_KERNELS=SSE4, for benchmarks and the golden
//! corpus), read once per process. Throws, listing the builds, where the cap
//! names none.
KernelBuild chooseKernels();

//! Caps chooseKernels at the build `name` on the calling thread, which warps
//! choose their build on (null: the environment's cap again), so that the
//! tests and mipwarp_golden run every build in one process without touching
//! the environment (tests/forced_kernels.hpp).
void capKernelsOnThisThread(const char* name);

//! Whether the default filter takes its exact weights at every pixel, no
//! phase tables (filter_gaussian_tables-inl.h), the tables' oracle: where
//! asked on this thread (askExactFilterOnThisThread), else where the
//! environment variable MIPWARP_FILTER is EXACT, read once per process.
bool exactFilterAsked();

//! Asks for the exact filter on the calling thread (false: the
//! environment's choice again), for the tests (tests/forced_kernels.hpp).
void askExactFilterOnThisThread(bool asked);

} // namespace mipwarp
} // namespace cv

#endif
