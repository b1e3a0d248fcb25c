#!/usr/bin/env bash
# Regenerates the example pictures in docs/img/ (see docs/img/README.md): bakes
# the bundled elbow and twist with each correction into out/doc_bakes/, then
# draws them with scripts/tools/render_compare.py. Needs build/bin/volskin (build it
# first, e.g. scripts/setup.sh build) and Debian's python3-matplotlib.
#   scripts/dev/make_doc_images.sh [PYTHON]     (default /usr/bin/python3)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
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
E="$root/testdata/elbow.gltf"
T="$root/testdata/twist.glb"
L=(--skinning lbs)
bake elbow_none "$E" "${L[@]}" --correction none
bake elbow_axis "$E" "${L[@]}" --correction axis
bake elbow_normal "$E" "${L[@]}" --correction normal
bake elbow_smooth "$E" "${L[@]}" --correction smooth
bake elbow_axis_uniform "$E" "${L[@]}" --correction axis --weighting uniform
bake elbow_normal_uniform "$E" "${L[@]}" --correction normal --weighting uniform
bake elbow_dqs "$E" --skinning dqs --correction none
bake elbow_cor "$E" --skinning cor --correction none
bake elbow_default "$E" --skinning cor  # CoR + smooth: the default until the shape round
bake twist_none "$T" "${L[@]}" --correction none
bake twist_axis "$T" "${L[@]}" --correction axis
bake twist_normal "$T" "${L[@]}" --correction normal
bake twist_smooth "$T" "${L[@]}" --correction smooth
bake twist_dqs "$T" --skinning dqs --correction none
bake twist_cor "$T" --skinning cor --correction none
bake twist_default "$T" --skinning cor

# The commands below are the ones docs/img/README.md quotes: run in out/doc_bakes.
cd "$b"
render=("$py" ../../scripts/tools/render_compare.py)
"${render[@]}" frames --out ../../docs/img/elbow_120.png --title "elbow at 120 deg: corrections on plain LBS, joint weighting" \
  LBS=elbow_none axis=elbow_axis normal=elbow_normal smooth=elbow_smooth
"${render[@]}" frames --out ../../docs/img/elbow_120_bases.png --title "elbow at 120 deg: base skinnings, and CoR + smooth (the old default)" \
  LBS=elbow_none DQS=elbow_dqs CoR=elbow_cor default=elbow_default
"${render[@]}" frames --out ../../docs/img/elbow_120_uniform.png --title "elbow at 120 deg, uniform weighting" \
  LBS=elbow_none axis-uniform=elbow_axis_uniform normal-uniform=elbow_normal_uniform
"${render[@]}" frames --out ../../docs/img/twist_090.png --time 0.5 --title "twist at 90 deg: corrections on plain LBS" \
  LBS=twist_none axis=twist_axis normal=twist_normal smooth=twist_smooth
"${render[@]}" frames --out ../../docs/img/twist_150.png --time 0.8333 --title "twist at 150 deg: corrections on plain LBS" \
  LBS=twist_none axis=twist_axis normal=twist_normal smooth=twist_smooth
"${render[@]}" frames --out ../../docs/img/twist_090_bases.png --time 0.5 --title "twist at 90 deg: base skinnings, and the default" \
  LBS=twist_none DQS=twist_dqs CoR=twist_cor default=twist_default
"${render[@]}" frames --out ../../docs/img/twist_150_bases.png --time 0.8333 --title "twist at 150 deg: base skinnings, and the default" \
  LBS=twist_none DQS=twist_dqs CoR=twist_cor default=twist_default
"${render[@]}" drift --out ../../docs/img/drift_elbow.png --title "elbow 0 -> 120 deg: volume drift per frame" \
  LBS=elbow_none axis=elbow_axis smooth=elbow_smooth DQS=elbow_dqs CoR=elbow_cor default=elbow_default
"${render[@]}" drift --out ../../docs/img/drift_twist.png --title "twist 0 -> 180 deg: volume drift per frame" \
  LBS=twist_none smooth=twist_smooth DQS=twist_dqs CoR=twist_cor default=twist_default
