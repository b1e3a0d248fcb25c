#!/usr/bin/env bash
# Regenerates the example pictures in docs/img/ (see docs/img/README.md): bakes
# the bundled elbow and twist with each correction into out/doc_bakes/, then
# draws them with scripts/render_compare.py. Needs build/bin/volskin (build it
# first, e.g. scripts/setup.sh build) and Debian's python3-matplotlib.
#   scripts/make_doc_images.sh [PYTHON]     (default /usr/bin/python3)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py="${1:-/usr/bin/python3}"
volskin="$root/build/bin/volskin"
b="$root/out/doc_bakes"
img="$root/docs/img"
mkdir -p "$b" "$img"

bake() {  # NAME INPUT ARGS...
  local name="$1" input="$2"
  shift 2
  "$volskin" bake "$input" -o "$b/$name" --force "$@" >/dev/null
}
bake elbow_none "$root/testdata/elbow.gltf" --correction none
bake elbow_axis "$root/testdata/elbow.gltf" --correction axis
bake elbow_normal "$root/testdata/elbow.gltf" --correction normal
bake elbow_axis_uniform "$root/testdata/elbow.gltf" --correction axis --weighting uniform
bake elbow_normal_uniform "$root/testdata/elbow.gltf" --correction normal --weighting uniform
bake twist_none "$root/testdata/twist.glb" --correction none
bake twist_axis "$root/testdata/twist.glb" --correction axis
bake twist_normal "$root/testdata/twist.glb" --correction normal

# The commands below are the ones docs/img/README.md quotes: run in out/doc_bakes.
cd "$b"
render=("$py" ../../scripts/render_compare.py)
"${render[@]}" frames --out ../../docs/img/elbow_120.png --title "elbow at 120 deg (last frame), joint weighting" \
  none=elbow_none axis=elbow_axis normal=elbow_normal
"${render[@]}" frames --out ../../docs/img/elbow_120_across.png --section-plane across \
  --title "elbow at 120 deg: section across the joint" none=elbow_none axis=elbow_axis normal=elbow_normal
"${render[@]}" frames --out ../../docs/img/elbow_120_uniform.png --title "elbow at 120 deg, uniform weighting" \
  none=elbow_none axis-uniform=elbow_axis_uniform normal-uniform=elbow_normal_uniform
"${render[@]}" frames --out ../../docs/img/twist_090.png --time 0.5 --title "twist at 90 deg (t = 0.5 s)" \
  none=twist_none axis=twist_axis normal=twist_normal
"${render[@]}" frames --out ../../docs/img/twist_150.png --time 0.8333 --title "twist at 150 deg (t = 0.833 s)" \
  none=twist_none axis=twist_axis normal=twist_normal
"${render[@]}" drift --out ../../docs/img/drift_elbow.png --title "elbow 0 -> 120 deg: volume drift per frame" \
  none=elbow_none axis=elbow_axis normal=elbow_normal axis-uniform=elbow_axis_uniform \
  normal-uniform=elbow_normal_uniform
"${render[@]}" drift --out ../../docs/img/drift_twist.png --title "twist 0 -> 180 deg: volume drift per frame" \
  none=twist_none axis=twist_axis normal=twist_normal
