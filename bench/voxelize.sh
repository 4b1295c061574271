#!/usr/bin/env bash
# Builds voxscene_bench_voxelize if needed and runs it with the defaults (72 catalog
# models, resolution 64, one thread); extra arguments go to the program.
#   bench/voxelize.sh [--models 0] [--json out.json] ...
# BUILD_DIR picks the build folder (default build/, the one scripts/setup.sh makes).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
bench_build voxscene_bench_voxelize
exec "$build/bench/voxscene_bench_voxelize" "$@"
