# The OpenImageIO bridge of the sample tools: kept out of the core library so
# that mipwarp itself depends on OpenCV alone.
if(DEFINED OPENCV_INITIAL_PASS) # OpenCV's build scanning <checkout>/modules for extra modules
  if(OPENCV_INITIAL_PASS)
    message(STATUS "mipwarp_io (OpenImageIO, for mipwarp's sample tools) is not an OpenCV module: skipped")
  endif()
  return()
endif()
find_package(OpenImageIO REQUIRED)
add_library(mipwarp_io src/mipwarp_io.cpp)
add_library(mipwarp::mipwarp_io ALIAS mipwarp_io)
target_include_directories(mipwarp_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mipwarp_io PUBLIC mipwarp OpenImageIO::OpenImageIO)
target_compile_options(mipwarp_io PRIVATE -Wall -Wextra)
