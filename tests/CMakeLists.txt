find_package(GTest REQUIRED)
add_executable(mipwarp_test
  test_main.cpp
  test_fast_paths.cpp
)
target_link_libraries(mipwarp_test PRIVATE mipwarp GTest::gtest_main)
target_compile_options(mipwarp_test PRIVATE -Wall -Wextra)
include(GoogleTest)
gtest_discover_tests(mipwarp_test DISCOVERY_TIMEOUT 60)
