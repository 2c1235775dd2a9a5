# OpenCV's CMake package for Debian's arm64 libopencv-core-dev and
# libopencv-imgproc-dev, which ship none of their own: Debian's OpenCVConfig
# is in libopencv-dev, which installs for one architecture only (its arm64
# package would remove the amd64 one). The two modules mipwarp's library
# needs, as the imported targets and variables OpenCV's own file defines;
# found through cmake/aarch64-linux-gnu.cmake.
set(_opencv_arch_lib /usr/lib/aarch64-linux-gnu)
set(OpenCV_INCLUDE_DIRS /usr/include/opencv4 /usr/include/aarch64-linux-gnu/opencv4)
set(OpenCV_SHARED ON)
set(OpenCV_LIBS "")
set(_opencv_missing "")
foreach(_m core imgproc)
  if(NOT TARGET opencv_${_m})
    add_library(opencv_${_m} SHARED IMPORTED)
    set_target_properties(opencv_${_m} PROPERTIES
      IMPORTED_LOCATION ${_opencv_arch_lib}/libopencv_${_m}.so.${OpenCV_VERSION}
      INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIRS}")
  endif()
  list(APPEND OpenCV_LIBS opencv_${_m})
endforeach()
set_property(TARGET opencv_imgproc PROPERTY INTERFACE_LINK_LIBRARIES opencv_core)
# Any other module (the samples' calib3d and imgcodecs) is not found: their
# arm64 packages would remove amd64 ones (libopencv-imgcodecs-dev pulls in
# OpenImageIO's), so the aarch64 build leaves the samples out.
foreach(_m ${OpenCV_FIND_COMPONENTS})
  if(NOT _m MATCHES "^(opencv_)?(core|imgproc)$")
    list(APPEND _opencv_missing ${_m})
  endif()
endforeach()
if(_opencv_missing)
  set(OpenCV_FOUND FALSE)
  set(OpenCV_NOT_FOUND_MESSAGE "Debian's arm64 OpenCV here has core and imgproc only, not: ${_opencv_missing}")
endif()
