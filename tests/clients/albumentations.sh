#!/usr/bin/env bash
# albumentations 2.0.8's own tests with cv2.warpPerspective / cv2.warpAffine
# replaced by mipwarp's: lists every failure that the replacement adds to a
# plain cv2 run (exit 1 if any). Installs what it needs, idempotently, in a venv
# of its own (build/clients/venv, seeing the system packages of
# .ci/install-deps.sh); options go to tests/clients/run_albumentations.py, which
# says where albumentations' tests come from (ALBUMENTATIONS_SRC, or a clone).
set -euo pipefail
cd "$(dirname "$0")/../.."

bash .ci/install-deps.sh
venv=build/clients/venv
# Debian's own python3 makes venvs only with python3-venv.
python3 -c 'import ensurepip' 2>/dev/null || { apt-get update -q && apt-get install -y -q --no-install-recommends python3-venv; }
[ -x "$venv/bin/python" ] || python3 -m venv --system-site-packages "$venv"
pip=("$venv/bin/python" -m pip install -q --disable-pip-version-check --root-user-action=ignore)
# albumentations and albucore pinned (the tests are 2.0.8's); the tests' own
# needs, without torch (see albumentations.py).
"${pip[@]}" albumentations==2.0.8 albucore==0.0.24 deepdiff==9.3.0 pytest-mock==3.17.0 \
  scikit-image==0.26.0 scikit-learn==1.9.1 pillow pytest-xdist==3.9.0
# mipwarp from this tree, rebuilt incrementally in a build folder kept across runs.
"${pip[@]}" --no-build-isolation --config-settings=build-dir=build/clients/wheel .
exec "$venv/bin/python" tests/clients/run_albumentations.py "$@"
