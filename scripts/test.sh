#!/usr/bin/env bash
# One command from a fresh clone: install, build with tests, run the whole suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" "$root/build" -DVOLSKIN_BUILD_TESTS=ON
cd "$root/build"
ctest --output-on-failure -j"$(nproc)"
