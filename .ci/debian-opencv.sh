# Sourced by .ci/static-deps.sh and .ci/opencv-plugin.sh: Debian's OpenCV
# source package, unpacked once under the cache, and the CMake flags that build
# its core and imgproc with nothing they can do without.

# OpenCV core and imgproc, nothing they can do without: no IPP, TBB, OpenMP,
# LAPACK, OpenCL, OpenGL, GUI, video, codecs, protobuf, ITT or carotene
# (Debian's dfsg tarball has no 3rdparty/ to build them from, and nothing may
# be downloaded). zlib, which core needs, is Debian's static libz.a
# (position-independent), not a shared one. The CPU baseline and dispatch list
# are OpenCV's defaults, written out so that the build machine's CPU does not
# choose them: for MIPWARP_ARCH, x86_64 unless .ci/release-wheel.sh builds
# for aarch64 (baseline NEON and FP16, no dispatch, as Debian's arm64 build).
opencv_package=opencv
case ${MIPWARP_ARCH:-x86_64} in
x86_64) opencv_cpu=(-DCPU_BASELINE=SSE3 -DCPU_DISPATCH=SSE4_1,SSE4_2,AVX,FP16,AVX2,AVX512_SKX) ;;
aarch64) opencv_cpu=(-DCPU_BASELINE=NEON,FP16 -DCPU_DISPATCH=) ;;
esac
opencv_flags=(
  -DBUILD_LIST=core,imgproc -DBUILD_SHARED_LIBS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON
  -DBUILD_TESTS=OFF -DBUILD_PERF_TESTS=OFF -DBUILD_EXAMPLES=OFF -DBUILD_DOCS=OFF -DBUILD_opencv_apps=OFF
  -DBUILD_JAVA=OFF -DBUILD_opencv_python3=OFF -DBUILD_opencv_python2=OFF -DOPENCV_GENERATE_PKGCONFIG=OFF
  "${opencv_cpu[@]}"
  -DWITH_IPP=OFF -DWITH_TBB=OFF -DWITH_OPENMP=OFF -DWITH_PTHREADS_PF=ON -DWITH_LAPACK=OFF -DWITH_EIGEN=OFF
  -DWITH_OPENCL=OFF -DWITH_OPENGL=OFF -DWITH_VA=OFF -DWITH_VA_INTEL=OFF -DWITH_CUDA=OFF -DWITH_VULKAN=OFF
  -DWITH_GTK=OFF -DWITH_QT=OFF -DWITH_FFMPEG=OFF -DWITH_GSTREAMER=OFF -DWITH_V4L=OFF -DWITH_1394=OFF
  -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_TIFF=OFF -DWITH_WEBP=OFF -DWITH_OPENJPEG=OFF -DWITH_JASPER=OFF
  -DWITH_OPENEXR=OFF -DWITH_GDAL=OFF -DWITH_GDCM=OFF -DWITH_IMGCODEC_HDR=OFF -DWITH_IMGCODEC_SUNRASTER=OFF
  -DWITH_IMGCODEC_PXM=OFF -DWITH_IMGCODEC_PFM=OFF
  -DWITH_PROTOBUF=OFF -DBUILD_PROTOBUF=OFF -DWITH_ITT=OFF -DWITH_CAROTENE=OFF -DWITH_ADE=OFF -DWITH_QUIRC=OFF
  -DWITH_VTK=OFF -DWITH_HALIDE=OFF -DWITH_ONNX=OFF -DWITH_OPENVX=OFF -DWITH_PLAIDML=OFF
  -DBUILD_ZLIB=OFF -DZLIB_LIBRARY=/usr/lib/${MIPWARP_ARCH:-x86_64}-linux-gnu/libz.a -DZLIB_INCLUDE_DIR=/usr/include
  -DOPENCV_DOWNLOAD_TRIES_LIST= -DBUILD_INFO_SKIP_TIMESTAMP=ON
)

ensure_deb_src() { # apt-get source needs a deb-src entry; add bookworm's once
  apt-get source --print-uris -q "$1" >/dev/null 2>&1 && return
  cat >/etc/apt/sources.list.d/mipwarp-deb-src.sources <<'SOURCES'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb-src
URIs: http://deb.debian.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
  apt-get update -q >&2
}

deb_source_version() { # package: the version apt-get source would fetch
  ensure_deb_src "$1"
  apt-get source --print-uris -q "$1" | sed -n "s/.* ${1}_\(.*\)\.dsc .*/\1/p"
}

deb_source() { # package version: unpacks it once into $cache/src/<package>-<version>/unpacked, prints that path
  local src="$cache/src/$1-$2"
  if [ ! -d "$src/unpacked" ]; then
    rm -rf "$src" && mkdir -p "$src"
    (cd "$src" && apt-get source -q "$1=$2" >&2 && mv "$(find . -mindepth 1 -maxdepth 1 -type d)" unpacked && rm -f ./*.tar.*)
  fi
  echo "$src/unpacked"
}
