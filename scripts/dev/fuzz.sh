#!/usr/bin/env bash
# Builds the libFuzzer target (clang, ASan + UBSan) and fuzzes the loader and
# one frame of bake for SECONDS (default 300), seeded with the bundled test data.
#   scripts/dev/fuzz.sh [SECONDS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds="${1:-300}"
command -v clang++ >/dev/null || { sudo_cmd=(); [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo); "${sudo_cmd[@]}" apt-get install -y -qq clang; }
CC=clang CXX=clang++ cmake -S "$root" -B "$root/build-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVOLSKIN_FUZZ=ON \
  -DVOLSKIN_BUILD_TESTS=OFF >/dev/null
cmake --build "$root/build-fuzz" -j"$(nproc)" --target volskin_fuzz_loader
corpus="$root/build-fuzz/corpus"
mkdir -p "$corpus" "$root/build-fuzz/crashes"
find "$root/testdata" -name '*.gl*' -size -100k -exec cp {} "$corpus/" \;
"$root/build-fuzz/bin/volskin_fuzz_loader" -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=10 \
  -artifact_prefix="$root/build-fuzz/crashes/" "$corpus"
