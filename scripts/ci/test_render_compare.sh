#!/usr/bin/env bash
# Runs the render_compare.py tests with the first python3 that has numpy and
# matplotlib: PATH's python3, then Debian's /usr/bin/python3 (or the list in
# $VOLSKIN_PYTHON). Prints "SKIPPED: matplotlib not installed" and exits 0
# when none has them (CTest reports that as skipped).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
for py in ${VOLSKIN_PYTHON:-python3 /usr/bin/python3}; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c 'import numpy, matplotlib' >/dev/null 2>&1; then
    exec "$py" "$here/test_render_compare.py" "$@"
  fi
done
echo "SKIPPED: matplotlib not installed (Debian: apt-get install python3-matplotlib python3-numpy)"
