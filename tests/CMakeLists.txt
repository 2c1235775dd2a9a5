find_package(GTest REQUIRED)
add_executable(mipwarp_test
  test_mipmap.cpp
  test_exact.cpp
  test_borders.cpp
  test_padded_levels.cpp
  test_opencv_interpolation.cpp
  test_filters.cpp
  test_remap.cpp
  test_reliability.cpp
  test_fast_paths.cpp
  test_kernel_paths.cpp
  test_trilinear_paths.cpp
  test_smooth.cpp
  test_cv2_parity.cpp
  test_phase_tables.cpp
  test_prefilter.cpp
  test_nan_holes.cpp
  test_linear_light.cpp
)
target_link_libraries(mipwarp_test PRIVATE mipwarp GTest::gtest_main)
# The tests reach the kernels only through the library's own builds (kernel_builds.hpp: each build's
# runWarp and its probes), never by compiling the per-build headers again; the other internal headers
# they include (the footprint sources, quad.hpp, weights.hpp, filter_setup.hpp) are compiled once.
target_include_directories(mipwarp_test PRIVATE ${PROJECT_SOURCE_DIR}/modules/mipwarp/src)
target_link_libraries(mipwarp_test PRIVATE glm::glm)
target_compile_options(mipwarp_test PRIVATE -Wall -Wextra)
include(GoogleTest)
# A test's time limit: 120 s natively, four times that where the tests run
# under an emulator (the aarch64 cross build under qemu, 10-20x slower) or
# under a sanitizer's instrumentation: the path tests that compare every
# build with a per-pixel reference (TrilinearPaths) took 100-120 s there on a
# loaded 2-core machine. A limit, not a timing assertion.
set(mipwarp_test_timeout 120)
if(CMAKE_CROSSCOMPILING_EMULATOR OR CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(mipwarp_test_timeout 480)
endif()
gtest_discover_tests(mipwarp_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${mipwarp_test_timeout})

# find_package(mipwarp) from another project (tests/consumer), as the README
# says: from an install into a scratch prefix, and from this build tree; a
# cross build's consumer with the same toolchain, run by its emulator.
string(REPLACE ";" " " emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
foreach(from install build-tree)
  string(MAKE_C_IDENTIFIER ${from} name)
  add_test(NAME Consumer.FindPackageAndLink.${name}
    COMMAND ${CMAKE_COMMAND}
      -DFROM=${from}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-${from}
      -DTOOLCHAIN=${CMAKE_TOOLCHAIN_FILE}
      "-DEMULATOR=${emulator}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_consumer.cmake)
  set_tests_properties(Consumer.FindPackageAndLink.${name} PROPERTIES TIMEOUT 300)
endforeach()
