#!/usr/bin/env bash
# mipwarp inside OpenCV: builds Debian's OpenCV 4.6 source (core, imgproc and
# the python3 bindings, static, nothing downloaded; .ci/debian-opencv.sh) with
# modules/ as OPENCV_EXTRA_MODULES_PATH, then runs tests/opencv_module against
# the built cv2: cv2.mipwarp against the installed nanobind package (the
# checkout's, `pip install .`), to the bit.
# The build tree is kept under ~/.cache/mipwarp/opencv-plugin-<version>-<hash
# of the flags, compiler and Python>; the checkout's modules/ are copied into it
# by content, so a clone elsewhere with the same sources rebuilds nothing and a
# change to mipwarp rebuilds opencv_mipwarp and cv2 only.
# OpenCV 4.6's bindings need numpy 1.x (numpy 2 support came with 4.10): a venv
# beside the build, seeing this interpreter's packages, with numpy 1.26 from PyPI.
# Usage: .ci/opencv-plugin.sh [--if-warm]   (--if-warm: skip, saying so, unless
# the build is cached; MIPWARP_CACHE moves the cache, MIPWARP_JOBS sets -j)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=debian-opencv.sh # opencv_package, opencv_flags, deb_source_version, deb_source
source "$root/.ci/debian-opencv.sh"
cache=${MIPWARP_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/mipwarp}
jobs=${MIPWARP_JOBS:-2}
python=python3
numpy=numpy==1.26.4

version=$(deb_source_version "$opencv_package")
flags=("${opencv_flags[@]}" -DBUILD_LIST=core,imgproc,mipwarp,python3,python_bindings_generator -DBUILD_opencv_python3=ON
       -DOPENCV_SKIP_PYTHON_LOADER=ON)
key=$(printf '%s\n' "${flags[*]}" "$numpy" "$("$python" -c 'import sys; print(sys.version)')" \
      "$(sha256sum "$(command -v "${CXX:-c++}")")" "$("${CXX:-c++}" --version | head -1)" | sha256sum | cut -c1-12)
work="$cache/opencv-plugin-$version-$key"
if [ "${1:-}" = --if-warm ] && [ ! -f "$work/.complete" ]; then
  echo "opencv-plugin: skipped, no cached build at $work (run .ci/opencv-plugin.sh once to make one)"
  exit 0
fi
mkdir -p "$work"
exec 9>"$work.lock" && flock 9 # one build at a time in the tree

if [ ! -x "$work/venv/bin/python" ]; then
  rm -rf "$work/venv"
  "$python" -m venv --system-site-packages "$work/venv"
  "$work/venv/bin/python" -m pip install -q --disable-pip-version-check "$numpy"
fi
py="$work/venv/bin/python"

# The checkout's modules/ by content: a file is rewritten (and so rebuilt) only when it differs.
mkdir -p "$work/modules"
(cd "$root/modules" && find . -type f) | while read -r f; do
  cmp -s "$root/modules/$f" "$work/modules/$f" || { mkdir -p "$(dirname "$work/modules/$f")" && cp "$root/modules/$f" "$work/modules/$f"; }
done
(cd "$work/modules" && find . -type f) | while read -r f; do [ -f "$root/modules/$f" ] || rm "$work/modules/$f"; done

configure() { # build-dir extra-modules-path: OpenCV's configure, its log in <build-dir>.log
  cmake -S "$(deb_source "$opencv_package" "$version")" -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Release "${flags[@]}" \
    -DPYTHON3_EXECUTABLE="$py" -DPYTHON3_INCLUDE_DIR="$("$py" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')" \
    -DPYTHON3_LIBRARY="$("$py" -c 'import sysconfig as s; print(s.get_config_var("LIBDIR") + "/" + s.get_config_var("LDLIBRARY"))')" \
    -DOPENCV_EXTRA_MODULES_PATH="$2" >"$1.log"
}
start=$SECONDS
if [ ! -f "$work/build/build.ninja" ]; then
  # The build takes the folder of modules (mipwarp_io there must skip itself);
  # the README's form, the module's own folder, is configured once beside it.
  configure "$work/build" "$work/modules"
  configure "$work/one-module" "$work/modules/mipwarp"
  for log in "$work/build.log" "$work/one-module.log"; do
    grep -q "To be built: .* mipwarp python3" "$log" || { echo "OpenCV's configure did not take mipwarp: $log" >&2 && exit 1; }
  done
  rm -rf "$work/one-module"
fi
cmake --build "$work/build" --target opencv_python3 -j "$jobs" >"$work/build-output.log" 2>&1 ||
  { grep -A12 -m3 "FAILED:" "$work/build-output.log" >&2; echo "the build failed: $work/build-output.log" >&2; exit 1; }
touch "$work/.complete"
echo "opencv-plugin: OpenCV $version with mipwarp built in $((SECONDS - start)) s at $work/build"

cv2_dir="$work/build/lib/python3"
# MIPWARP_CV2=0: the package compared is mipwarp's own code throughout; it
# would otherwise hand its unfiltered calls to the cv2 on the path, here
# this OpenCV 4.6 build, whose INTER_NEAREST is not cv2 5.1's.
PYTHONPATH="$cv2_dir" MIPWARP_CV2_DIR="$cv2_dir" MIPWARP_CV2=0 "$py" -m pytest "$root/tests/opencv_module" -q -p no:cacheprovider
