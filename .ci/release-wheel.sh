#!/usr/bin/env bash
# A release wheel, one that needs no system OpenCV: the extension linked with
# the static libraries of .ci/static-deps.sh (OpenCV core and imgproc), then
# tagged by auditwheel with the lowest manylinux tag its symbols allow, into
# dist/. Prints `auditwheel show` of it and, last, its path.
# Everything is compiled by zig's clang (PyPI's ziglang) against glibc 2.17,
# whose symbol versions zig carries: linked against this machine's glibc 2.36,
# pthread_create and the like would need glibc 2.34 (manylinux_2_34).
# Usage: .ci/release-wheel.sh [PYTHON]   (the interpreter the wheel is for; python3 by default)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
python=${1:-python3}
cache=${MIPWARP_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/mipwarp}
glibc=2.17
# auditwheel runs patchelf from the interpreter's scripts folder.
PATH="$("$python" -c 'import sysconfig; print(sysconfig.get_path("scripts"))'):$PATH"

# The compilers, one program each as CMake takes them. The build machine's
# /usr/include (zlib's and GLM's headers) goes after zig's own C and C++ headers.
zig=$("$python" -c 'import os, ziglang; print(os.path.join(os.path.dirname(ziglang.__file__), "zig"))')
toolchain="$cache/zig-$("$zig" version)-x86_64-linux-gnu.$glibc"
mkdir -p "$toolchain"
for tool in cc c++; do
  cat >"$toolchain/$tool.new" <<WRAPPER
#!/usr/bin/env bash
args=()
while [ \$# -gt 0 ]; do
  case "\$1" in
  -isystem|-I) if [ "\$2" = /usr/include ]; then args+=(-idirafter /usr/include); shift 2; continue; fi ;;
  -I/usr/include|-isystem/usr/include) args+=(-idirafter /usr/include); shift; continue ;;
  esac
  args+=("\$1"); shift
done
exec "$zig" $tool -target x86_64-linux-gnu.$glibc -mcpu=baseline "\${args[@]}"
WRAPPER
  chmod +x "$toolchain/$tool.new"
  if cmp -s "$toolchain/$tool.new" "$toolchain/$tool"; then rm "$toolchain/$tool.new"; else mv "$toolchain/$tool.new" "$toolchain/$tool"; fi
done
export CC="$toolchain/cc" CXX="$toolchain/c++"
# What zig links in (libc++, libc++abi, libunwind; zig's compiler-rt) ships its licences too.
for part in libcxx libcxxabi libunwind; do
  mkdir -p "$toolchain/share/licenses/$part" && cp "$(dirname "$zig")/lib/$part/LICENSE.TXT" "$toolchain/share/licenses/$part/"
done
mkdir -p "$toolchain/share/licenses/zig" && cp "$(dirname "$zig")/LICENSE" "$toolchain/share/licenses/zig/"

prefixes=$(bash "$root/.ci/static-deps.sh")
opencv_dir=$(find "${prefixes%%;*}" -name OpenCVConfig.cmake -printf '%h\n' -quit)

raw=$(mktemp -d)
trap 'rm -rf "$raw"' EXIT
# The build folder is kept for the next run; the flags keep the system OpenCV out of it.
"$python" -m pip wheel "$root" --no-deps --disable-pip-version-check -q -w "$raw" \
  -Cbuild-dir="$root/build-wheel/{wheel_tag}-glibc$glibc" \
  -Ccmake.define.MIPWARP_PORTABLE_WHEEL=ON \
  -Ccmake.define.CMAKE_PREFIX_PATH="$prefixes;$toolchain" \
  -Ccmake.define.OpenCV_DIR="$opencv_dir" \
  -Ccmake.define.CMAKE_FIND_PACKAGE_PREFER_CONFIG=ON >&2
mkdir -p "$root/dist"
"$python" -m auditwheel repair --plat auto -w "$root/dist" "$raw"/*.whl >&2
wheel=$(find "$root/dist" -name "$(basename "$raw"/*.whl | sed 's/-linux_x86_64.whl$//')-*manylinux*.whl" \
        -newer "$raw" -print -quit)
"$python" -m auditwheel show "$wheel" >&2
echo "$wheel"
