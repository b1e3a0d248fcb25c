#!/usr/bin/env bash
# clang-format (.clang-format) on the C++ lines changed since the merge base with a branch:
# the existing files are not reformatted wholesale (see .clang-format), so only what a change
# touches must be as clang-format writes it. Fails, printing clang-format's diff, otherwise.
#   scripts/dev/clang_format.sh                  the lines changed since the merge base with main
#   scripts/dev/clang_format.sh --changed [REF]  ... with REF (default main)
# Committed and uncommitted changes both count (the working tree against the merge base). A
# moved file counts only for the lines its move changed (git diff -M into clang-format-diff;
# git clang-format would take a moved file as all new). Installs Debian's clang-format (it
# brings clang-format-diff) with apt-get where it is missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
ref=main
if [ "${1:-}" = "--changed" ]; then
  ref="${2:-main}"
elif [ $# -gt 0 ]; then
  echo "usage: $0 [--changed [REF]]" >&2
  exit 2
fi
if ! command -v clang-format-diff >/dev/null 2>&1; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get install -y clang-format
fi
cd "$root"
if ! base="$(git merge-base HEAD "$ref" 2>/dev/null)"; then
  echo "clang_format: no merge base with $ref: nothing to check"
  exit 0
fi
out="$(git diff -U0 -M --no-color "$base" -- lib cli tests python bench examples fuzz |
       clang-format-diff -p1 -regex '.*\.(c|cc|cpp|h|hpp)')"
if [ -z "$out" ]; then
  echo "clang_format: the lines changed since $(git rev-parse --short "$base") ($ref) are formatted"
else
  printf '%s\n' "$out"
  echo "clang_format: the lines above, changed since $(git rev-parse --short "$base") ($ref), are not as .clang-format writes them (git diff -U0 -M $base | clang-format-diff -p1 -i formats them)" >&2
  exit 1
fi
