// pip's cv2 as mipwarp calls it, with the GIL held: where a WarpPlan gives a
// call (or a region of it) to OpenCV's warp, cv2's own warp computes it, cv2's
// pixels at cv2's cost (its IPP and SIMD kernels included), not the OpenCV
// build linked here. Nothing in the C++ core calls back into Python: the
// extension warps cv2's part before it runs the filter without the GIL.
#ifndef MIPWARP_PY_CV2_BRIDGE_HPP
#define MIPWARP_PY_CV2_BRIDGE_HPP

#include "common.hpp"

namespace mipwarp_py {

//! Takes cv2's compiled warpPerspective and warpAffine and its error type
//! into the module's `_cv2` (a namespace, None where cv2 cannot be imported
//! or MIPWARP_CV2 is 0), when mipwarp is imported: only cv2's compiled
//! functions, never one that a client put in their place later (one that
//! calls mipwarp would call itself). Tests may put stand-ins in `_cv2`.
void loadCv2(nb::module_ &m);

//! cv2's warp of a whole call (warpAffine where `affine`) into `dst` (an
//! array, or None for a new one), its result; an invalid object where cv2 is
//! not there, the destination is too large for it, or it declines the call
//! (raises cv2.error), which mipwarp's own warp then computes. Any other
//! error (MemoryError, KeyboardInterrupt) propagates.
nb::object warpByCv2(bool affine, nb::handle src, nb::handle M, cv::Size dsize, nb::handle dst, int flags,
                     int borderMode, const cv::Scalar &borderValue);

//! cv2's warp of the plan's openCVRegion() from `src` (level 0 as an array)
//! into that region of `dst`; false, dst untouched, where warpByCv2 gives
//! no result.
bool warpRegionByCv2(nb::handle src, const mw::WarpPlan &plan, const cv::Scalar &borderValue, cv::Mat &dst);

} // namespace mipwarp_py

#endif
