#!/usr/bin/env bash
# How close the bake's estimate is (issue 22): for each character and format,
# `bake --dry-run` (the estimated bytes and time, as printed: 3 significant
# digits), then the bake itself (the bytes written, the report excluded, and
# the seconds its summary gives, loading excluded as in the estimate), one run each.
#   scripts/tools/bench_estimate.sh [volskin] [character.gltf ...]
# Default: the bundled elbow, and CesiumMan and Fox from ../shared/assets when
# present. Outputs go to a temporary folder, removed at the end.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
volskin="${1:-$root/build/bin/volskin}"
shift || true
inputs=("$@")
if [ ${#inputs[@]} -eq 0 ]; then
  inputs=("$root/testdata/elbow.gltf")
  for c in CesiumMan/glTF-Binary/CesiumMan.glb Fox/glTF-Binary/Fox.glb; do
    [ -f "$root/../shared/assets/$c" ] && inputs+=("$root/../shared/assets/$c")
  done
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
printf "%-14s %-4s %14s %14s %6s %10s %10s %6s\n" character format est_bytes bytes ratio est_s s ratio
for input in "${inputs[@]}"; do
  for format in obj glb rig vat pc2 mdd; do
    out="$tmp/out"
    rm -rf "$out"
    est=$("$volskin" bake "$input" --format "$format" --dry-run -o "$out" 2>/dev/null | grep "dry run")
    # The bake's own seconds (its summary: the set-up and frames, loading excluded, as the estimate).
    secs=$("$volskin" bake "$input" --format "$format" -o "$out" 2>/dev/null | sed -nE 's/.*baked .* in ([0-9.]+) s: .*/\1/p')
    bytes=$(find "$out" -type f ! -name volume.csv ! -name .volskin-bake.json -printf "%s\n" | awk '{s += $1} END {print s}')
    est_s=$(sed -E "s/.* and the report, (about )?([0-9.<]+) s.*/\\2/" <<<"$est")
    est_b=$(sed -E 's/.*about ([0-9.]+ [KMGT]iB|[0-9]+ bytes) of files.*/\1/' <<<"$est")
    est_bytes=$(awk -v v="${est_b% *}" -v u="${est_b#* }" 'BEGIN { m = u == "KiB" ? 1024 : u == "MiB" ? 1048576 : u == "GiB" ? 1073741824 : 1; printf "%.0f", v * m }')
    printf "%-14s %-4s %14s %14s %6.2f %10s %10s %6.2f\n" "$(basename "${input%.*}")" "$format" "$est_bytes" "$bytes" \
      "$(awk -v a="$est_bytes" -v b="$bytes" 'BEGIN { print a / b }')" "$est_s" "$secs" \
      "$(awk -v a="$est_s" -v b="$secs" 'BEGIN { print (b > 0 ? a / b : 0) }')"
  done
done
