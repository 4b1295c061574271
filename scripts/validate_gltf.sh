#!/usr/bin/env bash
# Makes a scene.glb from the shipped fixture (voxelize -> gt-result -> assets index ->
# retrieve) and validates it with the Khronos glTF validator (npm `gltf-validator`,
# installed once under build/). Fails on any validator error; says "skipped" where node
# or the npm registry is not available, and fails instead under CI (CI=true), where it
# must run.
set -euo pipefail
cd "$(dirname "$0")/.."
skip() {
  if [[ ${CI:-} == true ]]; then echo "gltf validation: cannot run under CI ($1)" >&2; exit 1; fi
  echo "gltf validation: skipped ($1)"
  exit 0
}
vs=build/voxscene
work=build/test-gltf
tool=build/gltf-validator
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  skip "node/npm not installed"
fi
if [[ ! -d $tool/node_modules/gltf-validator ]]; then
  mkdir -p "$tool"
  if ! (cd "$tool" && npm install --silent --no-audit --no-fund gltf-validator@2.0.0-dev.3.10 >npm.log 2>&1); then
    skip "npm install gltf-validator failed, see $tool/npm.log"
  fi
fi
rm -rf "$work"
fixture=tests/data/front_tiny
$vs -q voxelize --front $fixture/house.json --future $fixture/future --room-type bedroom \
  --config configs/room_cpu.json --out "$work/rooms" >/dev/null
$vs -q gt-result --grid "$work/rooms" --out "$work/results" >/dev/null
$vs -q assets index --future $fixture/future --config configs/room_cpu.json --out "$work/cad.vsidx" >/dev/null
$vs -q retrieve --result "$work/results" --index "$work/cad.vsidx" >/dev/null
NODE_PATH="$tool/node_modules" node scripts/validate_gltf.js "$work"/results/*/scene.glb
