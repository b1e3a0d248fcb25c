#!/usr/bin/env bash
# One command from a fresh clone: install, build with tests, run the whole suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The picture and quality scripts' tests need numpy and matplotlib; the Python
# module (VOLSKIN_PYTHON=AUTO: built where pybind11 is found) pybind11 and pytest;
# the HTML report's browser test chromium and python3-websocket (Debian packages).
# Blender's tests run where blender is installed (.ci/run installs it) and skip elsewhere.
VOLSKIN_EXTRA_PACKAGES="python3-numpy python3-matplotlib pybind11-dev python3-pybind11 python3-dev python3-pytest chromium python3-websocket ${VOLSKIN_EXTRA_PACKAGES:-}" \
  "$root/scripts/setup.sh" "$root/build" -DVOLSKIN_BUILD_TESTS=ON -DVOLSKIN_BUILD_BENCH=ON -DVOLSKIN_QUICK_BUILD=OFF \
  -DVOLSKIN_PYTHON=AUTO
cd "$root/build"
ctest --output-on-failure -j"$(nproc)"
