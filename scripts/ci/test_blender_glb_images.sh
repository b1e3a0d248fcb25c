#!/usr/bin/env bash
# glb frames refer to one shared copy of each image by a relative uri: Blender
# (Debian 12's 3.4) imports a CesiumMan frame with its texture loaded, and the
# --embed-images frame too. Prints "SKIPPED: ..." and exits 0 where Blender or
# the shared characters are missing.
#   scripts/ci/test_blender_glb_images.sh VOLSKIN_CLI
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cli="$1"
input="$here/../../../shared/assets/CesiumMan/glTF/CesiumMan.gltf"
if ! command -v blender >/dev/null 2>&1; then
  echo "SKIPPED: blender is not installed (Debian: apt-get install blender)"; exit 0
fi
if [ ! -f "$input" ]; then
  echo "SKIPPED: the shared characters (../shared/assets) are not there"; exit 0
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for mode in shared embedded; do
  flag=""; [ "$mode" = embedded ] && flag="--embed-images"
  "$cli" bake "$input" -qq -o "$out/$mode" --format glb --frames 0:0 --oracle off $flag
  log="$(blender -b --factory-startup --python "$here/blender_check_glb_images.py" -- "$out/$mode/frame_0000.glb" 2>&1)" \
    || { echo "$log"; echo "FAILED: $mode: Blender did not load the frame's images"; exit 1; }
  echo "$log" | grep blender_check_glb_images
done
[ -f "$out/shared/texture_0.jpg" ] || { echo "FAILED: no shared texture_0.jpg"; exit 1; }
[ ! -e "$out/embedded/texture_0.jpg" ] || { echo "FAILED: --embed-images wrote texture_0.jpg"; exit 1; }
echo "glb frames load in Blender with shared and embedded images"
