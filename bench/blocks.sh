#!/usr/bin/env bash
# Builds voxscene_bench_blocks if needed and runs it: per-block time of extraction
# (of which the target SDF), encode and decode at K = 32, one thread; extra arguments
# go to the program.
#   bench/blocks.sh [--size 32] [--reps 200] [--rounds 5] [--json]
# BUILD_DIR picks the build folder (default build/, the one scripts/setup.sh makes).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
if [[ ! -f "$build/build.ninja" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
ninja -C "$build" voxscene_bench_blocks >&2
exec "$build/bench/voxscene_bench_blocks" "$@"
