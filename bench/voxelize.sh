#!/usr/bin/env bash
# Builds voxscene_bench_voxelize if needed and runs it with the defaults (72 catalog
# models, resolution 64, one thread); extra arguments go to the program.
#   bench/voxelize.sh [--models 0] [--json out.json] ...
# BUILD_DIR picks the build folder (default build/, the one scripts/setup.sh makes).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
ninja -C "$build" voxscene_bench_voxelize >&2
exec "$build/bench/voxscene_bench_voxelize" "$@"
