# The OpenImageIO bridge of the sample tools: kept out of the core library so
# that mipwarp itself depends on OpenCV alone.
find_package(OpenImageIO REQUIRED)
add_library(mipwarp_io src/mipwarp_io.cpp)
add_library(mipwarp::mipwarp_io ALIAS mipwarp_io)
target_include_directories(mipwarp_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mipwarp_io PUBLIC mipwarp OpenImageIO::OpenImageIO)
target_compile_options(mipwarp_io PRIVATE -Wall -Wextra)
