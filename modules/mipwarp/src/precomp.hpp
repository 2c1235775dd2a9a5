// Includes shared by the implementation files.
#ifndef MIPWARP_PRECOMP_HPP
#define MIPWARP_PRECOMP_HPP

#include "opencv2/mipwarp.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

#endif
