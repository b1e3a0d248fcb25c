#!/usr/bin/env bash
# Bakes every output format (and farm plans of obj, glb, rig and vat) with one
# volskin binary, so that two builds can be compared byte for byte:
#
#   scripts/dev/compare_bakes.sh bake BIN OUT     # e.g. main's build/bin/volskin -> /tmp/ref
#   scripts/dev/compare_bakes.sh compare REF NEW  # exit 0: the same bytes
#
# Inputs: testdata/*.glb, testdata/elbow.gltf and, when present,
# /work/shared/assets CesiumMan and Fox (override with VOLSKIN_ASSETS).
# Besides the files, stderr.log holds every run's warnings and diffs.log
# what `volskin diff` says of pairs of them. Every file is
# compared byte for byte (volume.csv holds no timings), except that the
# output folder's own path is replaced in plan.jsonl and stderr.log.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
assets=${VOLSKIN_ASSETS:-/work/shared/assets}

inputs() {
  ls "$root"/testdata/*.glb
  echo "$root/testdata/elbow.gltf"
  for c in CesiumMan Fox; do
    [ -f "$assets/$c/glTF-Binary/$c.glb" ] && echo "$assets/$c/glTF-Binary/$c.glb"
  done
  return 0
}

bake_all() {
  local bin=$1 out=$2
  rm -rf "$out" && mkdir -p "$out"
  bake_inputs "$bin" "$out" 2> "$out/stderr.log"  # the warnings, compared too
  refusals "$bin" "$out" "$(inputs | head -1)" 2>> "$out/stderr.log"
}

# What the formats refuse: exit codes and messages, into stderr.log.
refusals() {
  local bin=$1 out=$2 in=$3 guard="$2/guard" rc
  mkdir -p "$guard" && cp "$in" "$guard/"
  for args in "--format vat --frames 0-2" "--format vat --frames 1,3" "--format rig --frames 1,3" \
              "--format pc2 --frames 1,3" "--format mdd --frames 0-1,3" "--format obj --frames 1,3 --report r.csv"; do
    "$bin" bake "$in" $args -o "$out/refused" -q && rc=0 || rc=$?
    echo "bake $args: exit $rc" >&2
  done
  for f in pc2 mdd; do
    "$bin" plan "$in" -o "$out/refused-plan" --chunk 2 --format $f -q && rc=0 || rc=$?
    echo "plan $f: exit $rc" >&2
  done
  for f in obj glb rig vat pc2 mdd none; do  # the output guard: a bake that would overwrite its input
    local sel=--frames=0-1
    [ $f = vat ] && sel=--fps=5
    "$bin" bake "$guard/$(basename "$in")" --format $f $sel -o "$guard" -q --force && rc=0 || rc=$?
    echo "guard $f: exit $rc" >&2
  done
  return 0
}

bake_inputs() {
  local bin=$1 out=$2 n
  for in in $(inputs); do
    local stem
    stem=$(basename "${in%.*}")
    for f in obj glb rig pc2 mdd none; do
      "$bin" bake "$in" --format "$f" --frames 0-5 -o "$out/$stem/$f" -q
    done
    "$bin" bake "$in" --format obj --frames 1-3,5 -o "$out/$stem/obj-list" -q
    "$bin" bake "$in" --format obj --frames 0-3 --up z --scale 100 -o "$out/$stem/obj-axes" -q
    "$bin" bake "$in" --format vat --fps 10 -o "$out/$stem/vat" -q
    "$bin" bake "$in" --format vat --fps 10 --vat-precision float --vat-normals none -o "$out/$stem/vat-float" -q
    "$bin" bake "$in" --format rig --animation all --fps 10 -o "$out/$stem/rig-all" -q
    for f in obj glb rig vat; do
      local farm="$out/$stem/farm-$f" sel=(--frames 0-5)
      [ "$f" = vat ] && sel=(--fps 10)
      "$bin" plan "$in" -o "$farm" --chunk 2 --format "$f" "${sel[@]}" -q > /dev/null
      n=$(head -1 "$farm/plan.jsonl" | sed 's/.*"tasks":\([0-9]*\).*/\1/')
      for ((i = 0; i < n; i++)); do "$bin" bake --task "$i" "$farm/plan.jsonl" -q; done
      "$bin" merge "$farm" > /dev/null
    done
    local farm="$out/$stem/farm-rig-all"
    "$bin" plan "$in" -o "$farm" --chunk 3 --format rig --animation all --fps 10 -q > /dev/null
    n=$(head -1 "$farm/plan.jsonl" | sed 's/.*"tasks":\([0-9]*\).*/\1/')
    for ((i = 0; i < n; i++)); do "$bin" bake --task "$i" "$farm/plan.jsonl" -q; done
    "$bin" merge "$farm" > /dev/null
    local clip
    clip=$(ls "$out/$stem/rig-all" | grep -v '\.glb$' | head -1)
    # diff opens each format's folder (its reader from the format registry).
    for pair in "obj farm-obj/$stem" "glb farm-glb/$stem" "rig farm-rig/$stem" "vat farm-vat/$stem" "obj pc2" \
                "pc2 mdd" "obj glb" "obj-list obj" "rig-all/$clip farm-rig-all/$stem/$clip"; do
      set -- $pair
      echo "== diff $stem/$1 $stem/$2"
      "$bin" diff "$out/$stem/$1" "$out/$stem/$2" | sed "s#$out#OUT#g" || echo "exit $?"
    done >> "$out/diffs.log"
  done
}

compare() {
  local ref=$1 new=$2 bad=0
  diff -rq -x plan.jsonl -x stderr.log -x diffs.log "$ref" "$new" || bad=1
  while IFS= read -r f; do
    local rel=${f#"$ref"/}
    [ -f "$new/$rel" ] || { echo "missing: $new/$rel"; bad=1; continue; }
    cmp -s <(sed "s#$ref#OUT#g" "$f") <(sed "s#$new#OUT#g" "$new/$rel") || { echo "differs: $rel"; bad=1; }
  done < <(find "$ref" -name plan.jsonl -o -name stderr.log -o -name diffs.log)
  local files
  files=$(find "$ref" -type f | wc -l)
  if [ $bad = 0 ]; then echo "same: $files files under $ref and $new"; else echo "DIFFERENT"; fi
  return $bad
}

case ${1:-} in
  bake) bake_all "$2" "$3" ;;
  compare) compare "$2" "$3" ;;
  *) sed -n 2,12p "$0"; exit 2 ;;
esac
