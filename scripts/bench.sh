#!/usr/bin/env bash
# Benchmarks (not tests): correction cost against plain skinning on a generated
# 100k-vertex elbow (and CesiumMan when ../shared is present), and how the joint
# weighting exponents localise the correction on the bundled elbow.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" "$root/build"
cesium="$root/../shared/assets/CesiumMan/glTF-Binary/CesiumMan.glb"
extra=()
[ -f "$cesium" ] && extra=("$cesium")
"$root/build/bin/volskin_bench" "$root/testdata/elbow.gltf" 500 200 "${extra[@]}"
