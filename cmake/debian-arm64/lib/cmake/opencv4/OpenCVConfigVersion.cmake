# The version of Debian's arm64 OpenCV headers (OpenCVConfig.cmake beside this file).
file(STRINGS /usr/include/opencv4/opencv2/core/version.hpp _opencv_version_lines
     REGEX "^#define CV_VERSION_(MAJOR|MINOR|REVISION) +[0-9]+")
foreach(_line ${_opencv_version_lines})
  string(REGEX REPLACE "^#define CV_VERSION_([A-Z]+) +([0-9]+).*" "\\1;\\2" _pair "${_line}")
  list(GET _pair 0 _name)
  list(GET _pair 1 _value)
  set(_opencv_${_name} ${_value})
endforeach()
set(PACKAGE_VERSION ${_opencv_MAJOR}.${_opencv_MINOR}.${_opencv_REVISION})
set(PACKAGE_VERSION_COMPATIBLE FALSE)
if(NOT EXISTS /usr/lib/aarch64-linux-gnu/libopencv_imgproc.so)
  set(PACKAGE_VERSION_UNSUITABLE TRUE) # the arm64 packages are not installed
elseif(NOT PACKAGE_FIND_VERSION OR PACKAGE_FIND_VERSION_MAJOR EQUAL _opencv_MAJOR
       AND NOT PACKAGE_FIND_VERSION VERSION_GREATER PACKAGE_VERSION)
  set(PACKAGE_VERSION_COMPATIBLE TRUE)
  if(PACKAGE_FIND_VERSION VERSION_EQUAL PACKAGE_VERSION)
    set(PACKAGE_VERSION_EXACT TRUE)
  endif()
endif()
