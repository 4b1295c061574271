#!/usr/bin/env bash
# Builds if needed, validates an exported scene.glb with the Khronos glTF validator
# (scripts/validate_gltf.sh) and runs the Catch2 suite through ctest (the [.slow] tests
# are skipped; run build/tests/voxscene_tests "[.slow]" for those).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ ! -f build/build.ninja ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
ninja -C build -j"${VOXSCENE_JOBS:-2}"
bash scripts/validate_gltf.sh
ctest --test-dir build --output-on-failure "$@"
