// The core's sRGB decode and encode as module functions (toLinearLight,
// fromLinearLight, linearLightValue): for the tools, which keep a linear
// pyramid of a file, and for callers that warp linear light themselves.
// The warps' linearLight keyword runs them around a call (warps.cpp).
#ifndef MIPWARP_PY_LINEAR_LIGHT_HPP
#define MIPWARP_PY_LINEAR_LIGHT_HPP

#include "common.hpp"

namespace mipwarp_py {

//! The module's three functions, with their signatures and docstrings.
void defineLinearLight(nb::module_ &m);

} // namespace mipwarp_py

#endif
