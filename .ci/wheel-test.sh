#!/usr/bin/env bash
# The release wheel where only pip's cv2 is. In a private mount namespace where
# Debian's OpenCV, TBB, LAPACK, BLAS, GLX, X11 (and OpenImageIO) libraries are
# /dev/null, with a fresh venv that sees no system site packages:
#   1. the wheel alone: the tools say on one line which extra to install;
#   2. with opencv-python-headless and the extras: cv2 and mipwarp import in
#      both orders, and /proc/self/maps shows no system OpenCV;
#   3. the Python test suite passes (tests that need the C++ build or tools
#      from Debian skip, and say so);
#   4. `pip install .` without OpenCV's development files fails with one
#      message naming what to install;
#   5. the source distribution holds no pictures or benchmark JSON.
# Usage: .ci/wheel-test.sh [WHEEL]   (default: builds one with .ci/release-wheel.sh)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
wheel=${1:-$(bash "$root/.ci/release-wheel.sh")}

if [ "${MIPWARP_HIDDEN:-}" != 1 ]; then
  # Re-run this script inside a mount namespace of its own, the libraries hidden there only.
  export MIPWARP_HIDDEN=1
  exec unshare --mount --propagation private bash -c '
    find /usr/lib/x86_64-linux-gnu -type f \( -name "libopencv_*.so*" -o -name "libtbb*.so*" \
      -o -name "liblapack*.so*" -o -name "libblas*.so*" -o -name "libopenblas*.so*" -o -name "libgfortran*.so*" \
      -o -name "libGLX*.so*" -o -name "libGL.so*" -o -name "libGLdispatch*.so*" -o -name "libX11*.so*" \
      -o -name "libOpenImageIO*.so*" \) -exec mount --bind /dev/null {} \;
    for d in /usr/lib/x86_64-linux-gnu/cmake/opencv4 /usr/include/opencv4; do mount -t tmpfs none "$d"; done
    exec bash "$0" "$1"' "$0" "$wheel"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if python3 -c "import ctypes; ctypes.CDLL('libopencv_core.so.406')" 2>/dev/null; then
  echo "Debian's OpenCV is not hidden" >&2 && exit 1
fi

echo "== the wheel alone: $(basename "$wheel")"
python3 -m venv "$work/venv"
py="$work/venv/bin/python"
"$py" -m pip install -q --disable-pip-version-check "$wheel"
for tool in mipwarp-rectify mipwarp-plane mipwarp-batch; do
  if "$work/venv/bin/$tool" --help >"$work/out" 2>"$work/err"; then
    echo "$tool --help ran without the tools extra" >&2 && exit 1
  fi
  [ "$(wc -l <"$work/err")" = 1 ] && grep -q "pip install 'mipwarp\[tools\]'" "$work/err" ||
    { echo "$tool without the tools extra:" >&2 && cat "$work/err" >&2 && exit 1; }
done
echo "the tools name the extra to install: $(cat "$work/err")"

echo "== with opencv-python-headless and the extras"
# hypothesis at the version of the default suite (.ci/install-deps.sh), whose examples the suite derives.
"$py" -m pip install -q --disable-pip-version-check "$wheel[tools,dask,test]" \
  "hypothesis==$(python3 -c 'import hypothesis; print(hypothesis.__version__)')"
for order in "cv2, mipwarp" "mipwarp, cv2"; do "$py" "$root/.ci/import-beside-cv2.py" "$order"; done
"$work/venv/bin/mipwarp-rectify" --version

echo "== the Python test suite"
# From a folder of its own, so that nothing but the installed wheel is `mipwarp`.
(cd "$work" && "$py" -m pytest "$root/tests/python" -q -rs -p no:cacheprovider)

echo "== pip install . without OpenCV's development files"
if python3 -m pip wheel "$root" --no-deps --no-build-isolation --disable-pip-version-check -q -w "$work/none" \
   -Cbuild-dir="$work/build" >"$work/log" 2>&1; then
  echo "pip built mipwarp without OpenCV's development files" >&2 && exit 1
fi
grep -q "mipwarp cannot be built without:" "$work/log" && grep -q "apt-get install libopencv-dev" "$work/log" ||
  { cat "$work/log" >&2 && exit 1; }
grep -A3 "mipwarp cannot be built without:" "$work/log"

echo "== the source distribution"
(cd "$root" && python3 -c "from scikit_build_core.build import build_sdist; build_sdist('$work/sdist')" >/dev/null)
sdist=$(find "$work/sdist" -name 'mipwarp-*.tar.gz')
files=$(tar tzf "$sdist")
if grep -E '\.(png|jpg|json)$' <<<"$files"; then
  echo "$(basename "$sdist") holds the pictures or the benchmark JSON above" >&2 && exit 1
fi
echo "$(basename "$sdist"): $(wc -l <<<"$files") files, $(du -k "$sdist" | cut -f1) KB, no pictures or JSON"
echo "wheel test passed"
