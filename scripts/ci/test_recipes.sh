#!/usr/bin/env bash
# The Blender recipes, run headless on bakes of testdata/elbow.gltf (ctest
# blender_recipes, label external): apply_point_cache.py on PC2 and MDD (the
# evaluated positions at several frames = the OBJ bake's at float32), also
# with --up z --scale 100; import_frames.py on OBJ and glb frames;
# import_rig.py on the rig.
#   scripts/ci/test_recipes.sh PATH/TO/volskin
# Exits 77 with the reason printed where blender is missing.
set -euo pipefail
cli="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
blender="${BLENDER:-blender}"
if ! command -v "$blender" >/dev/null 2>&1; then
  echo "SKIPPED: blender not installed (Debian: apt-get install blender)"
  exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
input="$root/testdata/elbow.gltf"
bake() { "$cli" bake "$input" -q --frames 0:12 "$@"; }
bake -o "$work/obj" --format obj
bake -o "$work/glb" --format glb
bake -o "$work/pc2" --format pc2
bake -o "$work/mdd" --format mdd
bake -o "$work/obj_z" --format obj --up z --scale 100
bake -o "$work/pc2_z" --format pc2 --up z --scale 100
bake -o "$work/mdd_z" --format mdd --up z --scale 100
bake -o "$work/rig" --format rig
run() { "$blender" -b --factory-startup --python-exit-code 1 --python "$here/test_recipes.py" -- "$@"; }
run cache "$work/pc2/mesh.pc2" "$work/obj"
run cache "$work/mdd/mesh.mdd" "$work/obj"
run cache "$work/pc2_z/mesh.pc2" "$work/obj_z"
run cache "$work/mdd_z/mesh.mdd" "$work/obj_z"
run frames "$work/obj" "$work/obj"
run frames "$work/glb" "$work/obj"
run rig "$work/rig/elbow.glb" "$work/obj"
echo "blender recipes: all passed"
