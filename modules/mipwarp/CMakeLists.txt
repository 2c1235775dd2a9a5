# The core library: OpenCV (core, imgproc), GLM and Highway (headers only), nothing else.
# Two builds from the same sources: on its own (the top-level CMakeLists.txt,
# find_package(mipwarp), the nanobind package), or as an OpenCV extra module,
# opencv_mipwarp with cv2.mipwarp, when OpenCV's CMake runs this file
# (-DOPENCV_EXTRA_MODULES_PATH=<checkout>/modules/mipwarp, README "Inside OpenCV").

# No build contracts a multiply and an add into one FMA unless its code says
# so: every build then does the arithmetic its source states (the scalar
# references' order), whichever instruction set compiles it. cv2's
# INTER_NEAREST points are plain float arithmetic: a contracted multiply-add
# (-march with FMA) would move its ties. Every source, not the kernels alone:
# aarch64's baseline has FMA, and GCC's default would fuse the footprints',
# the pyramid's and the sources' arithmetic there, which x86-64's baseline
# computes unfused: the aarch64 SCALAR build gives x86-64's hashes on 6167
# of the golden corpus's 9737 filtered cases with it, 7020 without (the rest
# pass through OpenCV's own arm64 arithmetic: docs/architecture.md).
file(GLOB mipwarp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/src/*.cpp)
set_source_files_properties(${mipwarp_sources} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

if(DEFINED OPENCV_INITIAL_PASS) # inside OpenCV's build (cmake/OpenCVModule.cmake runs this file twice)
  set(missing "")
  include(${CMAKE_CURRENT_LIST_DIR}/cmake/mipwarpDependencies.cmake)
  if(missing)
    message(FATAL_ERROR "OpenCV's extra module mipwarp cannot be built without:${missing}")
  endif()
  # src/*.cpp are its sources; include/opencv2/mipwarp.hpp and misc/python/python_mipwarp.hpp
  # (the calls taking a Mipmap) are what cv2's generator wraps.
  ocv_define_module(mipwarp opencv_core opencv_imgproc WRAP python) # OpenCV's first pass returns here
  mipwarp_use_dependencies(${the_module})
  # OpenCV 4 compiles its modules as C++11; mipwarp's sources (not its header) need C++17.
  set_target_properties(${the_module} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  return()
endif()

# src/ by room (docs/architecture.md): entry points and validation, the
# destination, the pyramid, the footprint sources, INTER_NEAREST, the
# dispatcher (render.cpp), and the kernels' builds (warp_kernels.cpp and
# one file per filter and one for the pyramid's means, each compiled once
# per instruction set).
add_library(mipwarp
  src/arguments.cpp
  src/destination.cpp
  src/warp.cpp
  src/warp_plan.cpp
  src/linear_light.cpp
  src/remap.cpp
  src/mipmap.cpp
  src/border.cpp
  src/padded_levels.cpp
  src/footprint_classifier.cpp
  src/homography_footprints.cpp
  src/remap_footprints.cpp
  src/nearest.cpp
  src/nearest_points.cpp
  src/opencv_interpolation.cpp
  src/render.cpp
  src/warp_kernels.cpp
  src/kernels_gaussian.cpp
  src/kernels_ewa.cpp
  src/kernels_trilinear.cpp
  src/kernels_pyramid.cpp
)
add_library(mipwarp::mipwarp ALIAS mipwarp)
target_include_directories(mipwarp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mipwarp PUBLIC opencv_core opencv_imgproc)
mipwarp_use_dependencies(mipwarp) # GLM and Highway (cmake/mipwarpDependencies.cmake)
target_compile_options(mipwarp PRIVATE -Wall -Wextra)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS mipwarp EXPORT mipwarpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/opencv2/mipwarp.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/opencv2)
install(EXPORT mipwarpTargets NAMESPACE mipwarp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipwarp)
# The build tree is a package too: -Dmipwarp_DIR=<build>/modules/mipwarp finds
# this folder's mipwarpConfig.cmake, and it the targets exported here.
export(EXPORT mipwarpTargets NAMESPACE mipwarp:: FILE ${CMAKE_CURRENT_BINARY_DIR}/mipwarpTargets.cmake)
configure_package_config_file(cmake/mipwarpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mipwarpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipwarp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mipwarpConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mipwarpConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mipwarpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipwarp)
