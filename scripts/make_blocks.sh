#!/usr/bin/env bash
# Synthetic training data for the models: synth -> voxelize -> blocks.
#   scripts/make_blocks.sh ROOM_TYPES COUNT OUT [CONFIG] [SEED]
# ROOM_TYPES is one room type (bedroom|livingroom|diningroom|shelf) or several of one
# vocabulary joined by '+' (livingroom+diningroom); COUNT scenes of each.
# Writes OUT/synth (3D-FRONT houses, anchors, splits; OUT/synth/<type> for several
# types), OUT/rooms (voxelized rooms) and OUT/blocks (the block cache with
# train/val/test splits). Every step resumes.
set -euo pipefail
rooms=${1:?room type (bedroom|livingroom|diningroom|shelf, or livingroom+diningroom)}
count=${2:?scene count}
out=${3:?output folder}
config=${4:-configs/room_cpu.json}
seed=${5:-1}
B=${VOXSCENE:-build/voxscene}
[ -d data/cad ] || { echo "data/cad missing: run 'build/voxscene assets import-sh3d --out data/cad'" >&2; exit 1; }
IFS=+ read -ra types <<< "$rooms"
splits=()
for room in "${types[@]}"; do
  synth=$out/synth
  [ ${#types[@]} -gt 1 ] && synth=$out/synth/$room
  [ -f "$synth/splits.json" ] || $B synth --room-type "$room" --count "$count" --seed "$seed" --future data/cad --out "$synth"
  $B voxelize --front "$synth/houses" --future "$synth/future" --room-type "$room" --config "$config" --out "$out/rooms"
  splits+=(--split-file "$synth/splits.json")
done
$B blocks --rooms "$out/rooms" --config "$config" "${splits[@]}" --out "$out/blocks"
