// The calls themselves: each checks and wraps its arguments while holding
// the GIL (a numpy array becomes a cv::Mat header over the same memory), plans
// the warp (mw::WarpPlan), lets cv2 warp what the plan gives OpenCV, runs the
// filter with the GIL released, and returns dst or a new array that owns the
// cv::Mat the warp allocated.
#ifndef MIPWARP_PY_WARPS_HPP
#define MIPWARP_PY_WARPS_HPP

#include "common.hpp"

namespace mipwarp_py {

nb::object warpPerspective(nb::handle src, nb::handle M, nb::handle dsize, nb::handle dst, nb::handle flags,
                           nb::handle borderMode, nb::handle borderValue, const nb::kwargs &kwargs);
nb::object warpAffine(nb::handle src, nb::handle M, nb::handle dsize, nb::handle dst, nb::handle flags,
                      nb::handle borderMode, nb::handle borderValue, const nb::kwargs &kwargs);
nb::object remap(nb::handle src, nb::handle map1, nb::handle map2, nb::handle interpolation, nb::handle dst,
                 nb::handle borderMode, nb::handle borderValue, const nb::kwargs &kwargs);

} // namespace mipwarp_py

#endif
