#!/usr/bin/env bash
# Generation at the paper's 3D-FRONT resolution (configs/paper_3dfront.json: 64^3 blocks
# at 3.75 cm), speed only: a model package trained for one step (its weights are
# untrained, its cost is the trained one's), then `generate` on N copies of the shipped
# example bedroom (10 objects each), one draw an object (--attempts 1: an untrained model
# is rejected often, which would count its resampling), no retrieval:
#   - single-scene latency: one scene at a time on one thread (--threads 1 --jobs 1);
#   - batch throughput: two workers (one a core), each N/2 scenes in lockstep
#     (--jobs 2 --batch-scenes N/2): wall time / objects.
#   bench/paper_resolution.sh [N scenes (default 8)] [WORK (default /tmp/voxscene_bench_paper_resolution)]
# Env: BUILD_DIR (build/), STEPS (DDIM steps; default the config's 50).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
n="${1:-8}"
work="${2:-/tmp/voxscene_bench_paper_resolution}"
cfg="$root/configs/paper_3dfront.json"
bench_build voxscene
rm -rf "$work" && mkdir -p "$work"
# A few synthetic bedrooms voxelized and cut into 64^3 blocks: what the trainers read.
"$vs" --quiet synth --room-type bedroom --count 4 --seed 99 --future "$root/data/cad" --out "$work/synth" >&2
"$vs" --quiet --config "$cfg" voxelize --front "$work/synth/houses" --future "$work/synth/future" \
  --room-type bedroom --out "$work/rooms" >&2
"$vs" --quiet --config "$cfg" blocks --rooms "$work/rooms" --out "$work/blocks" >&2
"$vs" --quiet --config "$cfg" train-vqvae --data "$work/blocks" --out "$work/vq" --steps 1 >&2
"$vs" --quiet --config "$cfg" train-ldm --data "$work/blocks" --vqvae "$work/vq" --out "$work/ldm" --steps 1 >&2
"$vs" --quiet export-model --ldm "$work/ldm" --vqvae "$work/vq" --out "$work/model" --room-type bedroom >&2
python3 - "$root/data/examples/bedroom.json" "$n" "$work/anchors.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); s = a["scenes"][0]
a["scenes"] = [dict(s, scene_id=f"{s['scene_id']}_{k}") for k in range(int(sys.argv[2]))]
json.dump(a, open(sys.argv[3], "w"))
PY
steps=(); [[ -n "${STEPS:-}" ]] && steps=(--steps "$STEPS")
gen() {  # name global-flags generate-flags [anchors]
  local g=() j=()
  read -r -a g <<< "$2"; read -r -a j <<< "$3"
  "$vs" --quiet "${g[@]}" generate --no-retrieve --attempts 1 --model "$work/model" --anchors "${4:-$work/anchors.json}" \
    --out "$work/out_$1" "${steps[@]}" "${j[@]}" > "$work/$1.json"
}
python3 - "$work/anchors.json" "$work/one.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); a["scenes"] = a["scenes"][:1]; json.dump(a, open(sys.argv[2], "w"))
PY
gen latency "--threads 1" "--jobs 1" "$work/one.json"
gen throughput "" "--jobs 2 --batch-scenes $((n / 2 > 0 ? n / 2 : 1))"
python3 - "$work" "$n" <<'PY'
import json, os, sys
w, n = sys.argv[1], int(sys.argv[2])
lat, thr = (json.load(open(f"{w}/{k}.json")) for k in ("latency", "throughput"))
print(f"64^3 generation (paper_3dfront, untrained weights), {os.cpu_count()} cores; paper: one RTX 4090")
print()
print(f"| {'measure':<62} | {'s/object':>8} | {'paper':>6} |")
print(f"| {'-'*62} | {'-'*8}: | {'-'*6}: |")
print(f"| {'single-scene latency (1 scene, 1 thread)':<62} | {lat['seconds_per_object']:>8.2f} | {'2.86':>6} |")
label = f"batch throughput ({n} scenes, --jobs 2 --batch-scenes {max(1, n // 2)}): wall / objects"
print(f"| {label:<62} | {thr['wall_seconds_per_object']:>8.2f} | {'2.86':>6} |")
PY
