#!/usr/bin/env bash
# volskin as a package: installs the built library into a fresh prefix
# (cmake --install), configures examples/ as a project of its own that finds it
# with find_package(volskin CONFIG REQUIRED), builds it, runs the examples on
# testdata/elbow.gltf and features/multi_anim.gltf and checks what they print.
#   tests/package_test.sh BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER [LAUNCHER] [SANITIZE_FLAGS]
set -euo pipefail
build=$1 src=$2 work=$3 cxx=$4 launcher=${5:-} sanitize=${6:-}
fail() { echo "package_test: FAILED: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
for f in include/volskin/volskin.h include/volskin/version.h include/volskin/bake.h \
         lib/cmake/volskin/volskinConfig.cmake lib/cmake/volskin/volskinConfigVersion.cmake \
         lib/cmake/volskin/volskinTargets.cmake lib/libvolskin.a; do
  [ -f "$prefix/$f" ] || fail "the install has no $f"
done
# Only public headers are installed: no private folder came along.
[ ! -e "$prefix/include/volskin/bake/bake.h" ] && [ ! -e "$prefix/include/tiny_gltf.h" ] ||
  fail "private headers were installed"

# A project of its own: the source tree and its build are nowhere on its paths.
args=(-S "$src/examples" -B "$work/examples" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix"
      -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
[ -z "$launcher" ] || args+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
[ -z "$sanitize" ] || args+=(-DCMAKE_CXX_FLAGS="$sanitize" -DCMAKE_EXE_LINKER_FLAGS="$sanitize")
cmake "${args[@]}" >"$work/configure.log" || { cat "$work/configure.log"; fail "examples/ does not configure"; }
grep -q "volskin 0\.[0-9]*\.[0-9]* from $prefix/lib/cmake/volskin" "$work/configure.log" ||
  { cat "$work/configure.log"; fail "examples/ did not find the installed package"; }
cmake --build "$work/examples" -j2 >"$work/build.log" || { cat "$work/build.log"; fail "examples/ does not build"; }

elbow="$src/testdata/elbow.gltf"
"$work/examples/bake_drifts" "$elbow" >"$work/drifts.txt" || { cat "$work/drifts.txt"; fail "bake_drifts failed"; }
cat "$work/drifts.txt"
# Ten frames 0..9, each plain LBS losing volume (the elbow collapses) and
# corrected back to a drift below 1e-9.
awk '/^frame / { n++; if ($2 != n - 1) bad = "frame " $2 " out of order";
                 s = $6 < 0 ? -$6 : $6; c = $8 < 0 ? -$8 : $8;
                 if (!(c < 1e-9)) bad = "frame " $2 ": corrected drift " $8;
                 if ($2 > 0 && !(s > c)) bad = "frame " $2 ": skinned drift " $6 " not above the corrected " $8 }
     END { if (n != 10) bad = n " frame lines, not 10"; if (bad) { print bad; exit 1 } }' "$work/drifts.txt" ||
  fail "bake_drifts printed the wrong drifts"

"$work/examples/stream_frames" "$elbow" 12 >"$work/stream.txt" || { cat "$work/stream.txt"; fail "stream_frames failed"; }
tail -3 "$work/stream.txt"
[ "$(grep -c '^frame ' "$work/stream.txt")" -eq 12 ] || fail "stream_frames did not print 12 frames"
awk '/^frame / { if ($2 != n++) { print "frame " $2 " out of order"; exit 1 } }' "$work/stream.txt" ||
  fail "stream_frames' frames are not in order"
grep -q '^streamed 12 of 12 frames' "$work/stream.txt" || fail "stream_frames' summary is wrong"
# The frames move: the box of the last frame is not the first one's.
[ "$(grep '^frame 0 ' "$work/stream.txt" | cut -d' ' -f7-)" != "$(grep '^frame 11 ' "$work/stream.txt" | cut -d' ' -f7-)" ] ||
  fail "stream_frames' frames do not move"
# One Baker, every clip of a character with two: a folder of frames and a report each.
"$work/examples/bake_clips" "$src/testdata/features/multi_anim.gltf" "$work/clips" >"$work/clips.txt" ||
  { cat "$work/clips.txt"; fail "bake_clips failed"; }
grep -q '^set up in .* s: [1-9][0-9]* parts' "$work/clips.txt" || fail "bake_clips did not say its set-up: $(cat "$work/clips.txt")"
clips=$(grep -c '^clip .*: [1-9][0-9]* frames in ' "$work/clips.txt" || true)
[ "$clips" -eq "$(ls "$work/clips" | wc -l)" ] && [ "$clips" -ge 2 ] || fail "bake_clips baked $clips clips: $(cat "$work/clips.txt")"
for d in "$work"/clips/clip_*; do
  [ -f "$d/volume.csv" ] && ls "$d"/frame_*.obj >/dev/null || fail "bake_clips wrote no frames or report in $d"
done

# And a bad file is a volskin::Error with the exit code of bad input.
set +e
"$work/examples/bake_drifts" "$work/no_such.gltf" 2>"$work/bad.txt"
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "no_such.gltf" "$work/bad.txt" || fail "bake_drifts on a missing file: exit $rc, $(cat "$work/bad.txt")"
echo "package_test: OK"
