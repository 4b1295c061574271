#!/usr/bin/env bash
# Retrieval on ground truth: synthetic bedrooms (voxscene synth) -> test split ->
# voxelize -> gt-result (anchors from an anchor profile) -> assets index of the whole
# CAD folder -> retrieve with --method chamfer (with/without style clustering) and
# --method size; then voxscene_bench_retrieve (EDT vs FLANN per candidate, ranking
# agreement). Prints one JSON line per run on stdout.
#   bench/retrieve.sh [CAD_DIR (default data/cad)] [WORK_DIR (default /tmp/voxscene_bench_retrieve)]
# Env: BUILD_DIR (default build/), COUNT scenes to synthesise (150), PROFILE anchor
# profile for the anchors the size baseline sees (jitter), THREADS for index/voxelize.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cad="${1:-$root/data/cad}"
work="${2:-/tmp/voxscene_bench_retrieve}"
count="${COUNT:-150}"
profile="${PROFILE:-jitter}"
threads="${THREADS:-0}"
bench_build voxscene voxscene_bench_retrieve
cfg="$root/configs/room_cpu.json"
rm -rf "$work" && mkdir -p "$work/test_houses"
"$vs" --quiet synth --room-type bedroom --count "$count" --future "$cad" --out "$work/synth" --seed 1 >&2
python3 - "$work" <<'PY'
import json, shutil, sys
w = sys.argv[1]
for sid in json.load(open(f"{w}/synth/splits.json"))["test"]:
    shutil.copy(f"{w}/synth/houses/{sid.split('_')[0]}.json", f"{w}/test_houses/")
PY
"$vs" --threads "$threads" voxelize --config "$cfg" --front "$work/test_houses" --future "$cad" \
  --room-type bedroom --out "$work/rooms" >&2
"$vs" gt-result --grid "$work/rooms" --anchors "$work/synth/anchors/$profile.json" --out "$work/gt" >&2
"$vs" --threads "$threads" assets index --config "$cfg" --future "$cad" --out "$work/cad.vsidx" >&2
for run in "chamfer" "chamfer --no-style-cluster" "size"; do
  rm -rf "$work/run" && cp -r "$work/gt" "$work/run"
  # shellcheck disable=SC2086
  "$vs" --threads 1 --log-level error retrieve --config "$cfg" --result "$work/run" --index "$work/cad.vsidx" \
    --method $run
done
"$build/bench/voxscene_bench_retrieve" --config "$cfg" --result "$work/gt" --index "$work/cad.vsidx"
