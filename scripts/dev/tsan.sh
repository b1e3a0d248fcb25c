#!/usr/bin/env bash
# ThreadSanitizer check of the parallel bake (workers share the character, the
# topology and the writers; each has its own CGAL oracle): builds the CLI with
# -fsanitize=thread and bakes the bundled characters on two threads in every
# output format. Exits non-zero on any report.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build-tsan"
"$root/scripts/setup.sh" "$build" -DVOLSKIN_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS=-fsanitize=thread -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
status=0
for input in "$root/testdata/elbow.gltf" "$root/testdata/creature.gltf" \
             "$root/../shared/assets/CesiumMan/glTF-Binary/CesiumMan.glb"; do
  [ -f "$input" ] || { echo "SKIPPED: $input is absent"; continue; }
  for format in obj glb rig vat; do
    for correction in axis normal; do
      if ! TSAN_OPTIONS=halt_on_error=1 "$build/bin/volskin" bake "$input" -o "$out/x" --force -q --threads 2 \
           --fps 10 --format "$format" --correction "$correction" --close-holes; then
        echo "tsan: $(basename "$input") --format $format --correction $correction FAILED"
        status=1
      fi
    done
  done
  echo "tsan: $(basename "$input"): no report"
done
exit $status
