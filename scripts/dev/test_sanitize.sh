#!/usr/bin/env bash
# The whole test suite again, built with AddressSanitizer and UndefinedBehaviorSanitizer
# (run by .ci/run after scripts/test.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
"$root/scripts/setup.sh" "$root/build-asan" -DVOLSKIN_BUILD_TESTS=ON -DVOLSKIN_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
cd "$root/build-asan"
# The glTF-Validator installed for the main build (scripts/dev/install_validator.sh) serves here too.
VOLSKIN_VALIDATOR_DIR="${VOLSKIN_VALIDATOR_DIR:-$root/build/tools/validator}" \
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j"$(nproc)" -LE external  # Blender, Chromium and Python run uninstrumented programs
