#!/usr/bin/env bash
# Installs the Khronos glTF-Validator for scripts/ci/validate_gltf.mjs and the
# tests: Node.js and npm from Debian packages if missing, then the npm package
# gltf-validator into DIR/node_modules. Safe to run again.
#   scripts/dev/install_validator.sh [DIR]
# DIR: default $VOLSKIN_VALIDATOR_DIR, else build/tools/validator.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
dir="${1:-${VOLSKIN_VALIDATOR_DIR:-$root/build/tools/validator}}"
version="2.0.0-dev.3.10"  # the version testdata/README.md reports results for

if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "install_validator: installing nodejs npm"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends nodejs npm
fi

installed="$dir/node_modules/gltf-validator/package.json"
if [ -f "$installed" ] && grep -q "\"version\": \"$version\"" "$installed"; then
  echo "install_validator: gltf-validator $version already in $dir"
  exit 0
fi
mkdir -p "$dir"
npm install --prefix "$dir" --no-audit --no-fund --loglevel=error "gltf-validator@$version"
echo "install_validator: gltf-validator $version installed in $dir"
