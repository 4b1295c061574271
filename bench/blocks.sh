#!/usr/bin/env bash
# Builds voxscene_bench_blocks if needed and runs it: per-block time of extraction
# (of which the target SDF), encode and decode at K = 32, one thread; extra arguments
# go to the program.
#   bench/blocks.sh [--size 32] [--reps 200] [--rounds 5] [--json]
# BUILD_DIR picks the build folder (default build/, the one scripts/setup.sh makes).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
bench_build voxscene_bench_blocks
exec "$build/bench/voxscene_bench_blocks" "$@"
