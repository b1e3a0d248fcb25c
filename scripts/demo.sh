#!/usr/bin/env bash
# One command from a fresh clone: install, build (Release), bake the bundled
# collapsing-elbow character as plain LBS and with volskin's default correction,
# print the volume drift of both side by side (exact volumes of the written
# frames, CGAL re-checking the first, last and worst), and plot it when
# matplotlib is installed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Only the CLI and the library it links (no tests, no benchmarks), compiled as
# a few unity translation units at -O2/-O1: a quick first build
# (cmake/quick_build.cmake; its CPU time in BENCHMARKS.md).
VOLSKIN_BUILD_TARGET=volskin_cli \
  "$root/scripts/setup.sh" "$root/build" -DVOLSKIN_BUILD_TESTS=OFF -DVOLSKIN_BUILD_BENCH=OFF -DVOLSKIN_QUICK_BUILD=ON

volskin="$root/build/bin/volskin"
plain="$root/out/elbow_lbs"
corrected="$root/out/elbow_corrected"
"$volskin" bake "$root/testdata/elbow.gltf" -o "$plain" --force --skinning lbs --correction none
"$volskin" bake "$root/testdata/elbow.gltf" -o "$corrected" --force

# Columns by name: the report may grow columns, their order is its business.
column() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
plain_drift=$(column "$plain/volume.csv" exact_drift)
drift=$(column "$corrected/volume.csv" exact_drift)
moved=$(column "$corrected/volume.csv" max_displacement)
width=$(head -1 "$plain/volume.csv" | tr ',' '\n' | wc -l)

echo
echo "Elbow bending 0 -> 120 deg: volume drift per frame, V / V_target - 1 (exact, on the written OBJ)"
printf "%6s %7s %16s %16s %12s\n" frame time "plain LBS" corrected "max |u| (m)"
paste -d, "$plain/volume.csv" "$corrected/volume.csv" |
  awk -F, -v p="$plain_drift" -v c="$((width + drift))" -v u="$((width + moved))" \
    'NR > 1 && (NR - 2) % 5 == 0 { printf "%6d %7.3f %+15.4f%% %+15.2e%% %12.5f\n", $1, $2, 100 * $p, 100 * $c, $u }'
echo
echo "Frames: $corrected/frame_*.obj (corrected: the default, LBS skinning + smooth correction), $plain/frame_*.obj (plain LBS)"
echo "Reports: $corrected/volume.csv, $plain/volume.csv"

plot="$root/out/elbow_drift.png"
python=""  # a Python with numpy and matplotlib (Debian's, also when another python3 comes first in PATH)
for p in python3 /usr/bin/python3; do
  if [ -z "$python" ] && command -v "$p" >/dev/null && "$p" -c "import numpy, matplotlib" 2>/dev/null; then python=$p; fi
done
if [ -n "$python" ]; then
  "$python" "$root/scripts/tools/render_compare.py" drift --out "$plot" --title "elbow: volume drift per frame" \
    "plain LBS=$plain" "volskin=$corrected" >/dev/null
  echo "Plot: $plot"
else
  echo "Plot: skipped (no python3-numpy / python3-matplotlib; apt-get install them for $plot)"
fi
