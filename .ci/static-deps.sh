#!/usr/bin/env bash
# Builds the static libraries a release wheel links into its extension, from
# Debian's source packages, once: each into its own prefix under the cache,
# ~/.cache/mipwarp/<name>-<version>-<hash of its flags and compiler>. Prints the
# prefixes, ';'-separated, for CMAKE_PREFIX_PATH.
# A dependency is a recipe below (its Debian source package, CMake flags and
# licence files) and a name in `deps`; the wheel's CMake finds each one through
# CMAKE_PREFIX_PATH and ships its share/licenses/.
# The compilers are CC and CXX (.ci/release-wheel.sh sets zig's), part of the hash, as
# is the CMake toolchain of a cross build (CMAKE_TOOLCHAIN_FILE in the environment).
# Usage: .ci/static-deps.sh   (MIPWARP_CACHE moves the cache, MIPWARP_JOBS sets -j)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=debian-opencv.sh # opencv_package, opencv_flags, deb_source_version, deb_source
source "$root/.ci/debian-opencv.sh"
cache=${MIPWARP_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/mipwarp}
jobs=${MIPWARP_JOBS:-2}
deps=(opencv)

# Licences of what the static libraries hold, as share/licenses/<name>=<file in the source or absolute>:
# OpenCV's own, Debian's per-file copyright record of the source, and zlib's.
opencv_licenses=(opencv4/LICENSE=LICENSE opencv4/copyright=debian/copyright zlib/copyright=/usr/share/doc/zlib1g/copyright)

build() { # name: appends its prefix to `prefixes`, building it unless it is there
  local name=$1 package flags version key prefix src
  package=${name}_package && package=${!package}
  flags="${name}_flags[*]" && flags=${!flags}
  licenses="${name}_licenses[@]" && licenses=("${!licenses}")
  version=$(deb_source_version "$package")
  key=$(printf '%s\n' "$flags" "${licenses[@]}" "$(sha256sum "$(command -v "${CC:-cc}")" "$(command -v "${CXX:-c++}")")" \
        "$("${CXX:-c++}" --version | head -1)" ${CMAKE_TOOLCHAIN_FILE:+"$(cat "$CMAKE_TOOLCHAIN_FILE")"} | sha256sum | cut -c1-12)
  prefix="$cache/$name-$version-$key"
  if [ ! -f "$prefix/.complete" ]; then
    src=$(deb_source "$package" "$version")
    rm -rf "$prefix" "$prefix.build"
    # shellcheck disable=SC2086 # the flags are one word each
    cmake -S "$src" -B "$prefix.build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_INSTALL_PREFIX="$prefix" $flags >&2
    cmake --build "$prefix.build" -j "$jobs" >&2
    cmake --install "$prefix.build" >&2
    for entry in "${licenses[@]}"; do
      mkdir -p "$(dirname "$prefix/share/licenses/${entry%%=*}")"
      (cd "$src" && cp "${entry#*=}" "$prefix/share/licenses/${entry%%=*}")
    done
    rm -rf "$prefix.build"
    touch "$prefix/.complete"
  fi
  prefixes+=("$prefix")
}

prefixes=()
for d in "${deps[@]}"; do build "$d"; done
(IFS=';' && echo "${prefixes[*]}")
