#!/usr/bin/env bash
# Builds if needed, validates an exported scene.glb with the Khronos glTF validator
# (scripts/validate_gltf.sh) and runs the Catch2 suite through ctest, each case its own
# test, two at a time (VOXSCENE_JOBS); the [.slow] tests are skipped (run
# build/tests/voxscene_tests "[.slow]" for those). Extra arguments go to ctest
# (e.g. -L unit, -R "output guard").
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ ! -f build/build.ninja ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
ninja -C build -j"${VOXSCENE_JOBS:-2}"
bash scripts/validate_gltf.sh
ctest --test-dir build --output-on-failure -j"${VOXSCENE_JOBS:-2}" "$@"
