#!/usr/bin/env bash
# clang-tidy over the library's sources (lib/**/*.cpp, and the lib/ headers they include) with
# the checks in .clang-tidy, using the build's compile_commands.json (the top-level
# CMakeLists.txt sets CMAKE_EXPORT_COMPILE_COMMANDS). Fails on any warning.
#   scripts/dev/clang_tidy.sh [BUILD_DIR]                  every lib/ source the build compiles
#   scripts/dev/clang_tidy.sh [BUILD_DIR] --changed [REF]  the lib/ sources changed since the
#                                  merge base with REF (default main), plus a fixed set
#   scripts/dev/clang_tidy.sh [BUILD_DIR] FILE...          those files
# JOBS (default 2) files at a time. All of lib/ takes well over 5 minutes on 2 shared cores (the
# CGAL and Eigen translation units take a minute each), so .ci/run runs --changed after the
# tests. Installs clang-tidy with apt-get where it is missing (as root, or through sudo).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
[ $# -gt 0 ] && shift
build="$(cd "$build" && pwd)"
if ! command -v clang-tidy >/dev/null 2>&1; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get install -y clang-tidy
fi
[ -f "$build/compile_commands.json" ] || cmake -S "$root" -B "$build" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
cd "$root"
# Small sources of core/, mesh/ and correction/ known to pass: --changed always checks them.
fixed=(lib/volskin/core/float_format.cpp lib/volskin/core/frame_list.cpp lib/volskin/core/file_util.cpp
       lib/volskin/mesh/weld.cpp lib/volskin/mesh/volume.cpp lib/volskin/mesh/normals.cpp
       lib/volskin/mesh/components.cpp lib/volskin/correction/solve_axis.cpp
       lib/volskin/correction/solve_normal.cpp lib/volskin/correction/target_volume.cpp)
# The sources the build compiles (a file it does not, e.g. another platform's, has no flags).
compiled() { while read -r f; do
  [ -f "$f" ] && grep -q "\"file\": \"$root/$f\"" "$build/compile_commands.json" && echo "$f"; done; }
if [ "${1:-}" = "--changed" ]; then
  ref="${2:-main}"
  changed=()
  if base="$(git merge-base HEAD "$ref" 2>/dev/null)"; then
    mapfile -t changed < <(git diff --name-only "$base" -- 'lib/*.cpp')
  else
    echo "clang_tidy: no merge base with $ref: the fixed set only"
  fi
  mapfile -t files < <(printf '%s\n' "${fixed[@]}" "${changed[@]}" | sort -u | compiled)
elif [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files 'lib/*.cpp' | compiled)
fi
echo "clang_tidy: ${#files[@]} files, ${JOBS:-2} at a time ($(clang-tidy --version | grep -o 'version [0-9.]*'))"
start=$SECONDS
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
status=0
printf '%s\0' "${files[@]}" |
  xargs -0 -n 1 -P "${JOBS:-2}" clang-tidy -p "$build" --quiet --warnings-as-errors='*' >"$log" 2>&1 || status=$?
# clang-tidy prints "N warnings generated." for the system headers it suppresses: not findings.
grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' "$log" || true
findings=$(grep -c -E '(warning|error): ' "$log" || true)
echo "clang_tidy: $findings findings in $((SECONDS - start)) s"
[ "$status" -eq 0 ] && [ "$findings" -eq 0 ]
