# The sample tools: mipwarp_rectify and mipwarp_plane, reading and writing
# through the OpenImageIO bridge (modules/mipwarp_io, added before this folder
# by the top-level CMakeLists.txt, which adds their tests, tests/tools, after it).

add_library(mipwarp_tools STATIC tools.cpp)
target_include_directories(mipwarp_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mipwarp_tools PUBLIC mipwarp_io)
target_compile_definitions(mipwarp_tools PRIVATE MIPWARP_VERSION="${PROJECT_VERSION}")
target_compile_options(mipwarp_tools PRIVATE -Wall -Wextra)

foreach(tool rectify plane)
  add_executable(mipwarp_${tool} ${tool}.cpp)
  target_link_libraries(mipwarp_${tool} PRIVATE mipwarp_tools)
  target_compile_options(mipwarp_${tool} PRIVATE -Wall -Wextra)
  install(TARGETS mipwarp_${tool} RUNTIME DESTINATION bin)
endforeach()

add_subdirectory(fisheye)
