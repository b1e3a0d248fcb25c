#!/usr/bin/env bash
# The HTML report in headless Chromium (scripts/ci/test_html_report.py), with the
# first python3 that has the websocket module: PATH's python3, then Debian's
# /usr/bin/python3 (or the list in $VOLSKIN_PYTHON). Prints "SKIPPED: ..." and
# exits 0 when Chromium or the module is missing (CTest reports it as skipped).
#   test_html_report.sh CLI TESTDATA WORK [--images DIR --assets DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if ! command -v chromium >/dev/null 2>&1 && ! command -v chromium-browser >/dev/null 2>&1; then
  echo "SKIPPED: chromium not installed (Debian: apt-get install chromium python3-websocket)"
  exit 0
fi
for py in ${VOLSKIN_PYTHON:-python3 /usr/bin/python3}; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c 'import websocket' >/dev/null 2>&1; then
    exec "$py" "$here/test_html_report.py" "$@"
  fi
done
echo "SKIPPED: the python websocket module is not installed (Debian: apt-get install python3-websocket)"
