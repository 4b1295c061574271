#!/usr/bin/env bash
# The CUDA path, exercised: builds against a CUDA build of libtorch, runs the suite's
# [.cuda] tests (GPU against CPU, two ranks on the GPU) and the quick CPU suite's model
# tests there, then prints the model timing table on the GPU next to the CPU's.
#   CUDA_TORCH=/path/to/libtorch bash scripts/gpu_check.sh [BUILD_DIR (default build-cuda)]
# CUDA_TORCH: an unpacked CUDA libtorch (its share/cmake/Torch), or a Python torch's
# `python3 -c 'import torch; print(torch.utils.cmake_prefix_path)'`. The other
# dependencies are Debian's (scripts/setup.sh installs them).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
: "${CUDA_TORCH:?CUDA_TORCH: the prefix of a CUDA build of libtorch}"
build="${1:-$root/build-cuda}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$CUDA_TORCH" >/dev/null
ninja -C "$build" voxscene voxscene_tests voxscene_bench_models
"$build/voxscene" --device cuda doctor
"$build/tests/voxscene_tests" "[cuda],[ldm],[vqvae],[parallel]"
for cfg in room_cpu paper_3dfront; do
  for dev in cuda cpu; do
    "$build/bench/voxscene_bench_models" --config "$root/configs/$cfg.json" --device "$dev" --reps 2
  done
done
