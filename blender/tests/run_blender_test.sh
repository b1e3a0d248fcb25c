#!/usr/bin/env bash
# ctest's entry to the Blender add-on's test: run_blender_test.sh CLI MODULE_DIR|NONE
# Exit 77 (skipped, reason printed) where Blender is not installed.
set -uo pipefail
cli="$1" module_dir="$2"
if ! command -v blender >/dev/null; then
  echo "SKIPPED: Blender is not installed (apt-get install blender)"
  exit 77
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
[ "$module_dir" = "NONE" ] || export PYTHONPATH="$module_dir${PYTHONPATH:+:$PYTHONPATH}"
VOLSKIN_CLI="$cli" exec blender -b --factory-startup --python-exit-code 1 --python "$here/test_addon.py"
