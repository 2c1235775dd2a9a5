# A project of someone else's that uses mipwarp: find_package(mipwarp), link mipwarp::mipwarp.
cmake_minimum_required(VERSION 3.18)
project(mipwarp_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(mipwarp REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mipwarp::mipwarp)
