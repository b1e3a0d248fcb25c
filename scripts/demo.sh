#!/usr/bin/env bash
# One command from a fresh clone: install, build (Release), bake the bundled
# collapsing-elbow character and print its volume per frame.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" "$root/build" -DVOLSKIN_BUILD_TESTS=OFF

out="$root/out/elbow"
"$root/build/bin/volskin" bake "$root/testdata/elbow.gltf" -o "$out" --force

echo
echo "Volume of the elbow per frame (plain linear blend skinning), CGAL exact:"
awk -F, 'NR == 1 { printf "%6s %8s %14s %14s %12s\n", "frame", "time", "target", "exact", "drift" ; next }
         (NR - 2) % 5 == 0 { printf "%6d %8.3f %14.9f %14.9f %+11.4f%%\n", $1, $2, $4, $9, 100 * $10 }' "$out/volume.csv"
echo
echo "Frames: $out/frame_*.obj   Report: $out/volume.csv"
