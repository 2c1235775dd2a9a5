# The core library: it links OpenCV (core, imgproc) and nothing else; GLM and
# Google Highway are headers read at build time, neither exported.
# src/ by room (docs/architecture.md): entry points and validation, the
# destination, the pyramid, the footprint sources, INTER_NEAREST, the
# dispatcher (render.cpp), and the kernels' builds (warp_kernels.cpp,
# compiled once per instruction set).
add_library(mipwarp
  src/arguments.cpp
  src/destination.cpp
  src/warp.cpp
  src/remap.cpp
  src/mipmap.cpp
  src/border.cpp
  src/footprint_classifier.cpp
  src/homography_footprints.cpp
  src/remap_footprints.cpp
  src/nearest.cpp
  src/nearest_points.cpp
  src/render.cpp
  src/warp_kernels.cpp
)
add_library(mipwarp::mipwarp ALIAS mipwarp)
target_include_directories(mipwarp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mipwarp PUBLIC opencv_core opencv_imgproc PRIVATE $<BUILD_INTERFACE:glm::glm>) # header-only: nothing to export
target_compile_options(mipwarp PRIVATE -Wall -Wextra)
# Google Highway, headers only (src/simd_build.hpp): foreach_target.h
# re-includes warp_kernels.cpp by its name from src/, once per instruction set.
target_include_directories(mipwarp PRIVATE ${HWY_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
# No build contracts a multiply and an add into one FMA unless its code says
# so: every build then does the arithmetic its source states (the scalar
# references' order), whichever instruction set compiles it.
set_source_files_properties(src/warp_kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# cv2's INTER_NEAREST points are plain float arithmetic: a contracted
# multiply-add (-march with FMA) would move its ties.
set_source_files_properties(src/nearest_points.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS mipwarp EXPORT mipwarpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/opencv2/mipwarp.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/opencv2)
install(EXPORT mipwarpTargets NAMESPACE mipwarp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipwarp)
configure_package_config_file(cmake/mipwarpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mipwarpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipwarp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mipwarpConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mipwarpConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mipwarpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipwarp)
