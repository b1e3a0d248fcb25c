#!/usr/bin/env bash
# Regenerates the pictures of the real characters at their worst frames in
# docs/img/ (README, Shape): CesiumMan's knee (frame 15), Fox Run's hips (frame
# 33) and RiggedFigure's contact (frame 0, its most self-intersecting), each
# with plain LBS, Blender's DQS, the default and one alternative. Needs
# build/bin/volskin, ../shared/assets (the Khronos characters), Debian's
# blender (for the DQS panels) and python3-matplotlib.
#   scripts/dev/make_real_images.sh [PYTHON]     (default /usr/bin/python3)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
py="${1:-/usr/bin/python3}"
volskin="$root/build/bin/volskin"
assets="$root/../shared/assets"
b="$root/out/real_bakes"
[ -d "$assets" ] || { echo "make_real_images.sh: $assets is missing (the Khronos characters)" >&2; exit 1; }
command -v blender >/dev/null || { echo "make_real_images.sh: blender is not installed (apt-get install blender)" >&2; exit 1; }
mkdir -p "$b"

bake() {  # NAME INPUT ARGS...
  local name="$1" input="$2"
  shift 2
  "$volskin" bake "$input" -o "$b/$name" --force -q "$@"
}
dqs() {  # NAME INPUT FRAME [ARGS...]: Blender's DQS of one frame
  local name="$1" input="$2" frame="$3"
  shift 3
  rm -rf "${b:?}/$name"
  blender -b --factory-startup --python "$root/scripts/tools/blender_dqs_frames.py" -- "$input" "$b/$name" \
    --frames "$frame" "$@" >/dev/null 2>&1
}
render() { "$py" "$root/scripts/tools/render_compare.py" frames "$@"; }

C="$assets/CesiumMan/glTF-Binary/CesiumMan.glb"
F="$assets/Fox/glTF-Binary/Fox.glb"
R="$assets/RiggedFigure/glTF-Binary/RiggedFigure.glb"
bake cesium_lbs "$C" --skinning lbs --correction none --frames 0,15
bake cesium_default "$C" --frames 0,15
bake cesium_region "$C" --constraint region --frames 0,15
dqs cesium_dqs "$C" 15
bake fox_lbs "$F" --animation Run --skinning lbs --correction none --frames 0,33
bake fox_default "$F" --animation Run --frames 0,33
bake fox_region "$F" --animation Run --constraint region --frames 0,33
dqs fox_dqs "$F" 33 --animation Run
bake figure_lbs "$R" --skinning lbs --correction none --frames 0
bake figure_default "$R" --frames 0
bake figure_plane "$R" --contact plane --frames 0
dqs figure_dqs "$R" 0

cd "$b"
render --out "$root/docs/img/cesiumman_15.png" --frame 15 --section-plane auto \
  --title "CesiumMan, frame 15 (its largest LBS loss), whole" \
  LBS=cesium_lbs "Blender DQS=cesium_dqs/frame_0015.obj" default=cesium_default region=cesium_region
# The knee: the right leg seen from its side, the section across the thigh above the knee.
render --out "$root/docs/img/cesiumman_knee_15.png" --frame 15 --size 1800x600 --focus 0.15 --view=0,90 \
  --section-plane 0.052,0.46,0.21,0.17,-0.75,0.64 --title "CesiumMan, frame 15: the bent knee (right leg)" \
  LBS=cesium_lbs "Blender DQS=cesium_dqs/frame_0015.obj" default=cesium_default region=cesium_region
render --out "$root/docs/img/fox_run_33.png" --frame 33 --section-plane across \
  --title "Fox Run, frame 33 (its largest LBS loss): hips and tail" \
  LBS=fox_lbs "Blender DQS=fox_dqs/frame_0033.obj" default=fox_default region=fox_region
render --out "$root/docs/img/riggedfigure_0.png" --frame 0 --section-plane auto \
  --title "RiggedFigure, frame 0 (its most self-intersecting): where the limbs meet" \
  LBS=figure_lbs "Blender DQS=figure_dqs/frame_0000.obj" default=figure_default "contact plane=figure_plane"
