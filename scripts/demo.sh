#!/usr/bin/env bash
# One command from a fresh clone: install, build (Release), bake the bundled
# collapsing-elbow character with and without volume correction, and print the
# volume drift of both side by side (CGAL exact volumes of the written frames).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" "$root/build" -DVOLSKIN_BUILD_TESTS=OFF

volskin="$root/build/bin/volskin"
plain="$root/out/elbow_lbs"
corrected="$root/out/elbow_corrected"
"$volskin" bake "$root/testdata/elbow.gltf" -o "$plain" --force --correction none
"$volskin" bake "$root/testdata/elbow.gltf" -o "$corrected" --force

echo
echo "Elbow bending 0 -> 120 deg: volume drift per frame, V / V_target - 1 (CGAL exact, on the written OBJ)"
printf "%6s %7s %16s %16s %12s\n" frame time "plain LBS" corrected "max |u| (m)"
paste -d, "$plain/volume.csv" "$corrected/volume.csv" |
  awk -F, 'NR > 1 && (NR - 2) % 5 == 0 { printf "%6d %7.3f %+15.4f%% %+15.2e%% %12.5f\n", $1, $2, 100 * $10, 100 * $22, $23 }'
echo
echo "Frames: $corrected/frame_*.obj (corrected), $plain/frame_*.obj (plain LBS)"
echo "Reports: $corrected/volume.csv, $plain/volume.csv"
