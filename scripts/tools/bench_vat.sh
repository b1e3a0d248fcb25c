#!/usr/bin/env bash
# Peak resident memory of `volskin bake --format vat` at 100 and 1000 frames
# (the same clip sampled at a higher rate), against `--format none` (the bake
# without output) and the size the texture would take held whole: the VAT
# sink streams frame bands, so its peak must not grow with the frame count.
# Prints one table row per run; not a test (nothing is asserted).
#   scripts/tools/bench_vat.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
volskin="$build/bin/volskin"
[ -x "$volskin" ] || "$root/scripts/setup.sh" "$build"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

# Peak RSS (KiB) of one command, from the kernel's accounting of the child.
peak_kib() {
  python3 -c 'import resource, subprocess, sys
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$@"
}

# character, fps for 100 frames, fps for 1000 frames (K = round(clip length * fps))
cases=("$root/testdata/elbow.gltf 99 999")
cesium="$root/../shared/assets/CesiumMan/glTF-Binary/CesiumMan.glb"
[ -f "$cesium" ] && cases+=("$cesium 50.553 510.13")  # clip 0.0417 .. 2 s

printf '%-14s %7s %7s %-6s %14s %18s %16s\n' character frames threads format "peak RSS MiB" "positions.exr MiB" "whole-texture MiB"
for c in "${cases[@]}"; do
  read -r file fps100 fps1000 <<<"$c"
  name="$(basename "${file%.*}")"
  for fps in "$fps100" "$fps1000"; do
    for threads in 1 2; do
      for format in none vat; do
        dir="$out/$name-$fps-$threads-$format"
        kib=$(peak_kib "$volskin" bake "$file" -o "$dir" --format "$format" --fps "$fps" --threads "$threads" \
              --oracle off -q)
        frames=$(($(wc -l <"$dir/volume.csv") - 1))
        exr="" whole=""
        if [ "$format" = vat ]; then
          exr=$(python3 -c 'import os, sys; print("%.2f" % (os.path.getsize(sys.argv[1]) / 2**20))' "$dir/positions.exr")
          # What an image held whole would take: W * H texels of 4 floats.
          whole=$(python3 -c 'import json, sys; d = json.load(open(sys.argv[1]))
print("%.1f" % (d["width"] * d["height"] * 16 / 2**20))' "$dir/vat.json")
        fi
        printf '%-14s %7s %7s %-6s %14.1f %18s %16s\n' "$name" "$frames" "$threads" "$format" \
          "$(python3 -c "print($kib / 1024)")" "$exr" "$whole"
      done
    done
  done
done
