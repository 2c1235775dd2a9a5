#!/usr/bin/env bash
# A release wheel, one that needs no system OpenCV: the extension linked with
# the static libraries of .ci/static-deps.sh (OpenCV core and imgproc), then
# tagged by auditwheel with the lowest manylinux tag its symbols allow, into
# dist/. Prints `auditwheel show` of it and, last, its path.
# Usage: .ci/release-wheel.sh [PYTHON]   (the interpreter the wheel is for; python3 by default)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
python=${1:-python3}
# auditwheel runs patchelf from the interpreter's scripts folder.
PATH="$("$python" -c 'import sysconfig; print(sysconfig.get_path("scripts"))'):$PATH"
prefixes=$(bash "$root/.ci/static-deps.sh")
opencv_dir=$(find "${prefixes%%;*}" -name OpenCVConfig.cmake -printf '%h\n' -quit)

raw=$(mktemp -d)
trap 'rm -rf "$raw"' EXIT
# The build folder is kept for the next run; the flags keep the system OpenCV out of it.
"$python" -m pip wheel "$root" --no-deps --disable-pip-version-check -q -w "$raw" \
  -Cbuild-dir="$root/build-wheel/{wheel_tag}" \
  -Ccmake.define.MIPWARP_PORTABLE_WHEEL=ON \
  -Ccmake.define.CMAKE_PREFIX_PATH="$prefixes" \
  -Ccmake.define.OpenCV_DIR="$opencv_dir" \
  -Ccmake.define.CMAKE_FIND_PACKAGE_PREFER_CONFIG=ON >&2
mkdir -p "$root/dist"
"$python" -m auditwheel repair --plat auto -w "$root/dist" "$raw"/*.whl >&2
wheel=$(find "$root/dist" -name "$(basename "$raw"/*.whl | sed 's/-linux_x86_64.whl$//')-*manylinux*.whl" \
        -newer "$raw" -print -quit)
"$python" -m auditwheel show "$wheel" >&2
echo "$wheel"
