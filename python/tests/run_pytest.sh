#!/usr/bin/env bash
# ctest's entry to the Python module's tests: run_pytest.sh PYTHON MODULE_DIR CLI TESTDATA [pytest args]
# Exit 77 (skipped, reason printed) when the module was not built or pytest is missing.
set -uo pipefail
python="$1" module_dir="$2" cli="$3" testdata="$4"
shift 4
if [ "$module_dir" = "NONE" ]; then
  echo "SKIPPED: volskin was configured without the Python module (VOLSKIN_PYTHON=OFF, or pybind11-dev missing)"
  exit 77
fi
if ! "$python" -c "import pytest, numpy" 2>/dev/null; then
  echo "SKIPPED: $python cannot import pytest and numpy (apt-get install python3-pytest python3-numpy)"
  exit 77
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"
PYTHONPATH="$module_dir${PYTHONPATH:+:$PYTHONPATH}" VOLSKIN_CLI="$cli" VOLSKIN_TESTDATA="$testdata" \
  VOLSKIN_BUILD_DIR="$(dirname "$module_dir")" \
  exec "$python" -m pytest -rs -q -p no:cacheprovider "$@" .
