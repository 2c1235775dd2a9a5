#!/usr/bin/env bash
# An arm64 Python to run under emulation on this x86-64 machine: Debian's own
# arm64 python3.11 packages and the libraries they need, fetched with
# `apt-get download` and unpacked with `dpkg -x` into a sysroot (nothing is
# installed, so no amd64 package is touched), with PyPI's aarch64 wheels of
# what the tests import beside it. Once, under the cache:
# ~/.cache/mipwarp/arm64-python-<hash of the packages' versions and wheels>.
# Prints the path of `python3` there, a script that runs the interpreter with
# qemu-aarch64-static -L <sysroot> (no binfmt registration needed).
# Usage: .ci/arm-python.sh   (after .ci/arm.sh has installed qemu-user-static)
set -euo pipefail
cache=${MIPWARP_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/mipwarp}

# The interpreter, its standard library and headers (the wheel's build reads
# them), their libraries' closure (apt-cache depends --recurse, less dpkg's own
# tools), and libstdc++ for opencv-python-headless's extension.
packages=(
  python3.11-minimal libpython3.11-minimal libpython3.11-stdlib libpython3.11-dev libstdc++6
  libc6 libgcc-s1 gcc-12-base zlib1g libbz2-1.0 liblzma5 libzstd1 libexpat1 libffi8 libssl3 libsqlite3-0
  libncursesw6 libtinfo6 libreadline8 libuuid1 libcrypt1 libnsl2 libtirpc3 libdb5.3
  libgssapi-krb5-2 libk5crypto3 libkeyutils1 libkrb5-3 libkrb5support0 libcom-err2
)
# What the Python suite imports, as aarch64 wheels for CPython 3.11; hypothesis
# at the default suite's version (.ci/install-deps.sh), whose examples it derives.
hypothesis=$(sed -n 's/.*hypothesis==\([0-9.]*\).*/\1/p' "$(dirname "$0")/install-deps.sh")
wheels=(numpy opencv-python-headless pytest "hypothesis==$hypothesis")

versions=$(apt-cache policy "${packages[@]/%/:arm64}" | awk '/^[^ ]/ {sub(/:arm64:$/, ""); p = $0} /^  Candidate:/ {print p "=" $2}')
key=$(printf '%s\n' "$versions" "${wheels[@]}" | sha256sum | cut -c1-12)
root="$cache/arm64-python-$key"
if [ ! -f "$root/.complete" ]; then
  rm -rf "$root" && mkdir -p "$root/debs" "$root/sysroot"
  (cd "$root/debs" && apt-get download -q $(sed 's/=/:arm64=/' <<<"$versions") >&2)
  for deb in "$root"/debs/*.deb; do dpkg -x "$deb" "$root/sysroot"; done
  rm -rf "$root/debs"
  # The newest wheel of each for this interpreter, resolved by pip for aarch64.
  python3 -m pip install -q --disable-pip-version-check --target "$root/site" --only-binary=:all: \
    --platform manylinux2014_aarch64 --platform manylinux_2_28_aarch64 --python-version 3.11 --implementation cp \
    "${wheels[@]}" >&2
  cat >"$root/python3" <<EOF
#!/usr/bin/env bash
# Debian's arm64 python3.11 under qemu, its libraries from the sysroot alone.
export PYTHONPATH="\${PYTHONPATH:+\$PYTHONPATH:}$root/site" PYTHONNOUSERSITE=1
exec qemu-aarch64-static -L "$root/sysroot" "$root/sysroot/usr/bin/python3.11" "\$@"
EOF
  chmod +x "$root/python3"
  "$root/python3" -c 'import platform, numpy; assert platform.machine() == "aarch64"' >&2
  touch "$root/.complete"
fi
echo "$root/python3"
