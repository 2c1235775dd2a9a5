# Tests of the OpenImageIO bridge and the sample tools: the tools run as
# programs on small files and their outputs are checked against the library
# called directly. Added by the top-level CMakeLists.txt after samples/,
# whose tools they run.
find_package(GTest REQUIRED)
find_program(MIPWARP_MAKETX maketx PATHS /usr/bin NO_DEFAULT_PATH)
find_program(MIPWARP_MAKETX maketx)
add_executable(mipwarp_tools_test test_io.cpp test_tools.cpp test_command_line.cpp test_faults.cpp test_alpha.cpp)
target_link_libraries(mipwarp_tools_test PRIVATE mipwarp_tools GTest::gtest_main)
target_compile_options(mipwarp_tools_test PRIVATE -Wall -Wextra)
target_compile_definitions(mipwarp_tools_test PRIVATE
  MIPWARP_RECTIFY="$<TARGET_FILE:mipwarp_rectify>"
  MIPWARP_PLANE="$<TARGET_FILE:mipwarp_plane>"
  MIPWARP_FISHEYE="$<TARGET_FILE:fisheye_rectify>"
  MIPWARP_VERSION="${PROJECT_VERSION}"
  MIPWARP_MAKETX="${MIPWARP_MAKETX}")
add_dependencies(mipwarp_tools_test mipwarp_rectify mipwarp_plane fisheye_rectify)
include(GoogleTest)
gtest_discover_tests(mipwarp_tools_test DISCOVERY_TIMEOUT 60)
