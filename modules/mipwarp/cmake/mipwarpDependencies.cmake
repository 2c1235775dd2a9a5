# GLM and Google Highway (both headers only), found the same way whether
# mipwarp builds on its own (the top-level CMakeLists.txt) or as an OpenCV
# extra module (modules/mipwarp/CMakeLists.txt inside OpenCV's build): appends
# to `missing` one line per dependency not found, saying how to install it.
find_package(glm QUIET)
find_path(HWY_INCLUDE_DIR hwy/highway.h)
if(NOT glm_FOUND)
  string(APPEND missing "\n  GLM: apt-get install libglm-dev (Debian, Ubuntu), or -Dglm_DIR=<the folder holding glmConfig.cmake>")
endif()
if(NOT HWY_INCLUDE_DIR)
  string(APPEND missing "\n  Google Highway's headers: apt-get install libhwy-dev (Debian, Ubuntu), or -DHWY_INCLUDE_DIR=<the folder holding hwy/highway.h>")
endif()

# What the library's target takes from them, privately, in both builds.
# GLM by its headers rather than by linking glm::glm: an exported static
# library's link interface (this build tree's mipwarpTargets.cmake, OpenCV's
# OpenCVModules.cmake) would name glm::glm to every project that links it.
# Highway's debug checks off: HWY_DASSERT would call hwy::Abort, which only
# libhwy defines (a debug or sanitizer build). src/ is on the include path:
# Highway's foreach_target.h re-includes warp_kernels.cpp by its name, once
# per instruction set (src/simd_build.hpp).
function(mipwarp_use_dependencies target)
  target_include_directories(${target} PRIVATE ${HWY_INCLUDE_DIR} $<TARGET_PROPERTY:glm::glm,INTERFACE_INCLUDE_DIRECTORIES>
                                               ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(${target} PRIVATE HWY_IS_DEBUG_BUILD=0 $<TARGET_PROPERTY:glm::glm,INTERFACE_COMPILE_DEFINITIONS>)
endfunction()
