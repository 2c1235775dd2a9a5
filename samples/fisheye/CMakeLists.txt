# fisheye_rectify: cv::remap against cv::mipwarp::remap on a fisheye undistortion.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
add_executable(fisheye_rectify fisheye_rectify.cpp)
target_link_libraries(fisheye_rectify PRIVATE mipwarp opencv_calib3d opencv_imgcodecs)
target_compile_options(fisheye_rectify PRIVATE -Wall -Wextra)
target_compile_definitions(fisheye_rectify PRIVATE MIPWARP_VERSION="${PROJECT_VERSION}")
