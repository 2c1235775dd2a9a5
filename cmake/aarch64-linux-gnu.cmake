# Cross-compiles mipwarp for aarch64 Linux on an x86-64 Debian machine with
# Debian's own packages (.ci/arm.sh installs them): the cross compiler
# (crossbuild-essential-arm64) and the arm64 development packages beside the
# amd64 ones through multiarch (libopencv-core-dev:arm64,
# libopencv-imgproc-dev:arm64, libhwy-dev:arm64, libgtest-dev:arm64).
# The binaries run through qemu-aarch64-static, which CTest and GoogleTest's
# test discovery call as the emulator (no binfmt registration needed).
#   cmake -S . -B build-aarch64 --toolchain cmake/aarch64-linux-gnu.cmake -DMIPWARP_BUILD_SAMPLES=OFF
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# -L /: the arm64 libraries that multiarch installed in /usr/lib/aarch64-linux-gnu.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L /)

# Packages for aarch64 only: /usr/lib/aarch64-linux-gnu/cmake and the
# arch-independent ones (GLM's in /usr/share, /usr/lib/cmake), never
# x86_64-linux-gnu's, which CMAKE_LIBRARY_ARCHITECTURE leaves out. Debian's
# arm64 OpenCV core and imgproc ship no CMake package (it is in
# libopencv-dev, which installs for one architecture only): debian-arm64/
# holds one for those two.
list(APPEND CMAKE_PREFIX_PATH ${CMAKE_CURRENT_LIST_DIR}/debian-arm64)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
