// What every file of the Python extension shares: nanobind, mipwarp's C++
// API, and their namespaces' short names. The extension's own code is in
// namespace mipwarp_py, a file per job: arrays (numpy <-> cv::Mat), the
// pyramid (mipwarp.Mipmap), the arguments (cv2's conventions), the cv2
// bridge, the calls (warps), their signatures and docstrings (docs), and the
// module.
#ifndef MIPWARP_PY_COMMON_HPP
#define MIPWARP_PY_COMMON_HPP

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <opencv2/mipwarp.hpp>

#include <string>

namespace nb = nanobind;
namespace mw = cv::mipwarp;

#endif
