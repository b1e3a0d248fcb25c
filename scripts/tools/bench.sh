#!/usr/bin/env bash
# Benchmarks (not tests), issue 13: one table of per-frame costs -- plain LBS,
# each correction method, each base skinning, the fast exact and the CGAL
# volume, each writer, the default bake -- on generated characters of 10k, 100k
# and 1M vertices and on the bundled ones (and CesiumMan and Fox when
# ../shared is present), against Blender 3.4's armature evaluation when
# `blender` is installed (apt-get install blender); then peak memory and the
# thread speed-up on a generated 34k-vertex, 59-primitive character; then the
# joint weighting's localisation table on the bundled elbow (README).
#   scripts/tools/bench.sh [--quick] [--repeats N]     (--quick: no 1M character, no CGAL bakes, no memory run)
# Generated characters go to build/bench_data (volskin_make_character), bake
# outputs to build/bench_out (removed after each bake). Takes 30 to 60 minutes.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
"$root/scripts/setup.sh" "$root/build" -DVOLSKIN_BUILD_BENCH=ON -DVOLSKIN_QUICK_BUILD=OFF
command -v blender >/dev/null || echo "bench.sh: blender is not installed (apt-get install blender): no Blender rows"
/usr/bin/python3 "$root/scripts/tools/bench_table.py" "$root/build" --json "$root/build/bench_results.json" "$@"
echo
"$root/build/bin/volskin_bench" "$root/testdata/elbow.gltf" 0 0
