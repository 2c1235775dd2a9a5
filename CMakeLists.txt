cmake_minimum_required(VERSION 3.18)
project(mipwarp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MIPWARP_BUILD_TESTS   "Build the C++ test suite (GoogleTest)" ON)
option(MIPWARP_BUILD_SAMPLES "Build the sample tools (needs OpenImageIO)" ON)
option(MIPWARP_BUILD_BENCH   "Build the benchmarks" ON)
option(MIPWARP_BUILD_PYTHON  "Build the Python extension (nanobind)" OFF)
option(MIPWARP_BUILD_FUZZ    "Build the libFuzzer target (clang; see .ci/fuzz.sh)" OFF)
option(MIPWARP_PORTABLE_WHEEL "Link the Python extension for a release wheel: a static OpenCV and libstdc++ inside, \
their symbols hidden, their licences installed (see .ci/release-wheel.sh)" OFF)

# What is missing, in one message that says how to install it, or which
# option leaves out the part that needs it.
set(opencv_parts core imgproc)
if(MIPWARP_BUILD_SAMPLES)
  list(APPEND opencv_parts calib3d imgcodecs) # samples/fisheye
endif()
find_package(OpenCV 4 QUIET COMPONENTS ${opencv_parts})
# Headers only needs Highway's debug checks off: in a debug or sanitizer build
# HWY_DASSERT calls hwy::Abort, which lives in libhwy (not in the wheel).
add_compile_definitions(HWY_IS_DEBUG_BUILD=0)
set(missing "")
if(NOT OpenCV_FOUND)
  string(REPLACE ";" ", " parts "${opencv_parts}")
  string(APPEND missing "\n  OpenCV 4 (${parts}) with its development files: apt-get install libopencv-dev \
(Debian, Ubuntu), or -DOpenCV_DIR=<the folder holding OpenCVConfig.cmake>; calib3d and imgcodecs only for \
the samples (-DMIPWARP_BUILD_SAMPLES=OFF)")
endif()
include(modules/mipwarp/cmake/mipwarpDependencies.cmake) # GLM and Highway
if(MIPWARP_BUILD_SAMPLES)
  find_package(OpenImageIO QUIET)
  if(NOT OpenImageIO_FOUND)
    string(APPEND missing "\n  OpenImageIO, for the sample tools: apt-get install libopenimageio-dev (Debian, Ubuntu), \
or -DOpenImageIO_DIR=<the folder holding OpenImageIOConfig.cmake>, or -DMIPWARP_BUILD_SAMPLES=OFF")
  endif()
endif()
if(MIPWARP_BUILD_TESTS)
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    string(APPEND missing "\n  GoogleTest, for the C++ tests: apt-get install libgtest-dev (Debian, Ubuntu), \
or -DGTest_ROOT=<its install prefix>, or -DMIPWARP_BUILD_TESTS=OFF")
  endif()
endif()
if(missing)
  message(FATAL_ERROR "mipwarp cannot be built without:${missing}\n"
    "Google Benchmark is optional: bench/ builds mipwarp_micro where libbenchmark-dev is found.\n"
    "For Python alone, a wheel that needs no system OpenCV: bash .ci/release-wheel.sh")
endif()

add_subdirectory(modules/mipwarp)

if(MIPWARP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MIPWARP_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(MIPWARP_BUILD_SAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/samples/CMakeLists.txt)
  add_subdirectory(modules/mipwarp_io) # the OpenImageIO bridge of the sample tools
  add_subdirectory(samples)
  if(MIPWARP_BUILD_TESTS)
    add_subdirectory(tests/tools) # runs the sample tools
  endif()
endif()
if(MIPWARP_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(MIPWARP_BUILD_PYTHON OR SKBUILD)
  add_subdirectory(python)
endif()
