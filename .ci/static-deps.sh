#!/usr/bin/env bash
# Builds the static libraries a release wheel links into its extension, from
# Debian's source packages, once: each into its own prefix under the cache,
# ~/.cache/mipwarp/<name>-<version>-<hash of its flags and compiler>. Prints the
# prefixes, ';'-separated, for CMAKE_PREFIX_PATH.
# A dependency is a recipe below (its Debian source package, CMake flags and
# licence files) and a name in `deps`; the wheel's CMake finds each one through
# CMAKE_PREFIX_PATH and ships its share/licenses/.
# The compilers are CC and CXX (.ci/release-wheel.sh sets zig's), part of the hash.
# Usage: .ci/static-deps.sh   (MIPWARP_CACHE moves the cache, MIPWARP_JOBS sets -j)
set -euo pipefail
cache=${MIPWARP_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/mipwarp}
jobs=${MIPWARP_JOBS:-2}
deps=(opencv)

# OpenCV core and imgproc, nothing they can do without: no IPP, TBB, OpenMP,
# LAPACK, OpenCL, OpenGL, GUI, video, codecs, protobuf, ITT or carotene
# (Debian's dfsg tarball has no 3rdparty/ to build them from). zlib, which core
# needs, is Debian's static libz.a (position-independent), not a shared one.
# The CPU baseline and dispatch list are OpenCV's defaults, written out so that
# the build machine's CPU does not choose them.
opencv_package=opencv
opencv_flags=(
  -DBUILD_LIST=core,imgproc -DBUILD_SHARED_LIBS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON
  -DBUILD_TESTS=OFF -DBUILD_PERF_TESTS=OFF -DBUILD_EXAMPLES=OFF -DBUILD_DOCS=OFF -DBUILD_opencv_apps=OFF
  -DBUILD_JAVA=OFF -DBUILD_opencv_python3=OFF -DBUILD_opencv_python2=OFF -DOPENCV_GENERATE_PKGCONFIG=OFF
  -DCPU_BASELINE=SSE3 -DCPU_DISPATCH=SSE4_1,SSE4_2,AVX,FP16,AVX2,AVX512_SKX
  -DWITH_IPP=OFF -DWITH_TBB=OFF -DWITH_OPENMP=OFF -DWITH_PTHREADS_PF=ON -DWITH_LAPACK=OFF -DWITH_EIGEN=OFF
  -DWITH_OPENCL=OFF -DWITH_OPENGL=OFF -DWITH_VA=OFF -DWITH_VA_INTEL=OFF -DWITH_CUDA=OFF -DWITH_VULKAN=OFF
  -DWITH_GTK=OFF -DWITH_QT=OFF -DWITH_FFMPEG=OFF -DWITH_GSTREAMER=OFF -DWITH_V4L=OFF -DWITH_1394=OFF
  -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_TIFF=OFF -DWITH_WEBP=OFF -DWITH_OPENJPEG=OFF -DWITH_JASPER=OFF
  -DWITH_OPENEXR=OFF -DWITH_GDAL=OFF -DWITH_GDCM=OFF -DWITH_IMGCODEC_HDR=OFF -DWITH_IMGCODEC_SUNRASTER=OFF
  -DWITH_IMGCODEC_PXM=OFF -DWITH_IMGCODEC_PFM=OFF
  -DWITH_PROTOBUF=OFF -DBUILD_PROTOBUF=OFF -DWITH_ITT=OFF -DWITH_CAROTENE=OFF -DWITH_ADE=OFF -DWITH_QUIRC=OFF
  -DWITH_VTK=OFF -DWITH_HALIDE=OFF -DWITH_ONNX=OFF -DWITH_OPENVX=OFF -DWITH_PLAIDML=OFF
  -DBUILD_ZLIB=OFF -DZLIB_LIBRARY=/usr/lib/x86_64-linux-gnu/libz.a -DZLIB_INCLUDE_DIR=/usr/include
  -DOPENCV_DOWNLOAD_TRIES_LIST= -DBUILD_INFO_SKIP_TIMESTAMP=ON
)
# Licences of what the static libraries hold, as share/licenses/<name>=<file in the source or absolute>:
# OpenCV's own, Debian's per-file copyright record of the source, and zlib's.
opencv_licenses=(opencv4/LICENSE=LICENSE opencv4/copyright=debian/copyright zlib/copyright=/usr/share/doc/zlib1g/copyright)

ensure_deb_src() { # apt-get source needs a deb-src entry; add bookworm's once
  apt-get source --print-uris -q "$1" >/dev/null 2>&1 && return
  cat >/etc/apt/sources.list.d/mipwarp-deb-src.sources <<'EOF'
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
EOF
  apt-get update -q >&2
}

build() { # name: appends its prefix to `prefixes`, building it unless it is there
  local name=$1 package flags version key prefix src
  package=${name}_package && package=${!package}
  flags="${name}_flags[*]" && flags=${!flags}
  licenses="${name}_licenses[@]" && licenses=("${!licenses}")
  ensure_deb_src "$package"
  version=$(apt-get source --print-uris -q "$package" | sed -n "s/.* ${package}_\(.*\)\.dsc .*/\1/p")
  key=$(printf '%s\n' "$flags" "${licenses[@]}" "$(sha256sum "$(command -v "${CC:-cc}")" "$(command -v "${CXX:-c++}")")" \
        "$("${CXX:-c++}" --version | head -1)" | sha256sum | cut -c1-12)
  prefix="$cache/$name-$version-$key"
  if [ ! -f "$prefix/.complete" ]; then
    src="$cache/src/$package-$version"
    if [ ! -d "$src/unpacked" ]; then
      rm -rf "$src" && mkdir -p "$src"
      (cd "$src" && apt-get source -q "$package=$version" >&2 && mv "$(find . -mindepth 1 -maxdepth 1 -type d)" unpacked && rm -f ./*.tar.*)
    fi
    rm -rf "$prefix" "$prefix.build"
    # shellcheck disable=SC2086 # the flags are one word each
    cmake -S "$src/unpacked" -B "$prefix.build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_INSTALL_PREFIX="$prefix" $flags >&2
    cmake --build "$prefix.build" -j "$jobs" >&2
    cmake --install "$prefix.build" >&2
    for entry in "${licenses[@]}"; do
      mkdir -p "$(dirname "$prefix/share/licenses/${entry%%=*}")"
      (cd "$src/unpacked" && cp "${entry#*=}" "$prefix/share/licenses/${entry%%=*}")
    done
    rm -rf "$prefix.build"
    touch "$prefix/.complete"
  fi
  prefixes+=("$prefix")
}

prefixes=()
for d in "${deps[@]}"; do build "$d"; done
(IFS=';' && echo "${prefixes[*]}")
