#!/usr/bin/env bash
# Installs what volskin needs from Debian 12 packages (only what is missing) and
# builds it. Used by demo.sh and test.sh; safe to run again.
#   scripts/setup.sh [BUILD_DIR] [extra cmake args...]
# VOLSKIN_BUILD_TARGET=name builds that target only (and what it links), not all.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
shift || true

packages=(build-essential cmake pkg-config python3 libcgal-dev libgmp-dev libmpfr-dev libtinygltf-dev
          libcli11-dev libopenexr-dev doctest-dev nlohmann-json3-dev libeigen3-dev ${VOLSKIN_EXTRA_PACKAGES:-})
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "volskin setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j"$(nproc)" ${VOLSKIN_BUILD_TARGET:+--target "$VOLSKIN_BUILD_TARGET"}
