#!/usr/bin/env bash
# One command from a fresh clone: install, build with tests, run the whole suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The picture and quality scripts' tests need numpy and matplotlib, the HTML
# report's browser test chromium and python3-websocket (Debian packages).
VOLSKIN_EXTRA_PACKAGES="python3-numpy python3-matplotlib chromium python3-websocket" \
  "$root/scripts/setup.sh" "$root/build" -DVOLSKIN_BUILD_TESTS=ON -DVOLSKIN_BUILD_BENCH=ON -DVOLSKIN_QUICK_BUILD=OFF
cd "$root/build"
ctest --output-on-failure -j"$(nproc)"
