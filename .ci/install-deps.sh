#!/usr/bin/env bash
# Installs every system and Python package mipwarp's build, tests and tools need.
# Idempotent: a second run only checks that everything is present.
set -euo pipefail

debian_packages=(
  build-essential cmake ninja-build pkg-config
  libopencv-dev libopenimageio-dev openimageio-tools libglm-dev libhwy-dev
  libgtest-dev libbenchmark-dev imagemagick fonts-dejavu-core
  clang libclang-rt-14-dev
)
missing=()
for p in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# hypothesis is pinned: its version decides the derandomized examples, and so
# the Python suite's verdict (docs/reliability.md).
python_packages=(
  nanobind scikit-build-core numpy opencv-python-headless OpenImageIO
  pytest matplotlib numba tqdm hypothesis==6.173.3 dask distributed auditwheel patchelf ziglang
)
python3 -m pip install -q --disable-pip-version-check "${python_packages[@]}"
