#!/usr/bin/env bash
# The whole test suite from a fresh Debian machine: installs what it needs
# (idempotently), builds the library, its tests and tools, runs the C++ tests
# with CTest, installs the Python package and runs the Python tests.
set -euo pipefail
cd "$(dirname "$0")/.."

bash .ci/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMIPWARP_BUILD_TESTS=ON -DMIPWARP_BUILD_SAMPLES=ON -DMIPWARP_BUILD_BENCH=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
python3 -m pip install --root-user-action=ignore --disable-pip-version-check -q .
python3 -m pytest tests/python -q
