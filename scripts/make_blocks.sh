#!/usr/bin/env bash
# Synthetic training data for the models: synth -> voxelize -> blocks.
#   scripts/make_blocks.sh ROOM_TYPE COUNT OUT [CONFIG] [SEED]
# writes OUT/synth (3D-FRONT houses, anchors, splits), OUT/rooms (voxelized rooms) and
# OUT/blocks (the block cache with train/val/test splits). Every step resumes.
set -euo pipefail
room=${1:?room type (bedroom|livingroom|diningroom|shelf)}
count=${2:?scene count}
out=${3:?output folder}
config=${4:-configs/room_cpu.json}
seed=${5:-1}
B=${VOXSCENE:-build/voxscene}
[ -d data/cad ] || { echo "data/cad missing: run 'build/voxscene assets import-sh3d --out data/cad'" >&2; exit 1; }
[ -f "$out/synth/splits.json" ] || $B synth --room-type "$room" --count "$count" --seed "$seed" --future data/cad --out "$out/synth"
$B voxelize --front "$out/synth/houses" --future "$out/synth/future" --room-type "$room" --config "$config" --out "$out/rooms"
$B blocks --rooms "$out/rooms" --config "$config" --split-file "$out/synth/splits.json" --out "$out/blocks"
