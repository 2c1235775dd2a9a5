// Includes shared by the implementation files.
#ifndef MIPWARP_PRECOMP_HPP
#define MIPWARP_PRECOMP_HPP

#include "opencv2/mipwarp.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

//! Keeps a function out of line where inlining it would crowd a hot loop's registers.
#if defined(__GNUC__)
#define MIPWARP_NOINLINE __attribute__((noinline))
#else
#define MIPWARP_NOINLINE
#endif

#endif
