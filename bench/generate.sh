#!/usr/bin/env bash
# End-to-end generation time next to the paper's Table S2 (RTX 4090, M3D-Shelf):
# `generate` (diffusion + decoding + write-back) and `retrieve` (Soft Chamfer, one
# thread) over the first N scenes of an anchors file; then `evaluate`.
#   bench/generate.sh MODEL ANCHORS [N (default 20)] [WORK (default /tmp/voxscene_bench_generate)]
# Env: BUILD_DIR (build/), INDEX (asset index; default: built from data/cad into WORK),
#      STEPS (DDIM steps; default: the run's), THREADS (torch threads; default all cores).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
model="${1:?LDM run folder}"
anchors="${2:?anchors file}"
n="${3:-20}"
work="${4:-/tmp/voxscene_bench_generate}"
rm -rf "$work/out" && mkdir -p "$work"
python3 - "$anchors" "$n" "$work/anchors.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); a["scenes"] = a["scenes"][: int(sys.argv[2])]
json.dump(a, open(sys.argv[3], "w"))
PY
index="${INDEX:-$work/cad.vsidx}"
[[ -f "$index" ]] || "$vs" --quiet assets index --future "$root/data/cad" --config "$root/configs/room_cpu.json" --out "$index" >&2
steps=(); [[ -n "${STEPS:-}" ]] && steps=(--steps "$STEPS")
"$vs" --quiet --threads "${THREADS:-0}" generate --no-retrieve --anchors "$work/anchors.json" --model "$model" --out "$work/out" \
  "${steps[@]}" > "$work/generate.json"
t0=$(date +%s.%N)
"$vs" --quiet --threads 1 retrieve --result "$work/out" --index "$index" > "$work/retrieve.txt"
t1=$(date +%s.%N)
"$vs" --quiet evaluate --results "$work/out" --out "$work/metrics.json" > /dev/null
python3 - "$work" "$t0" "$t1" <<'PY'
import json, sys
w, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
g = json.load(open(f"{w}/generate.json"))
m = json.load(open(f"{w}/metrics.json"))
ret = t1 - t0
obj, sc = max(1, g["objects"]), max(1, g["generated"])
print(f"{g['generated']} scenes, {g['objects']} objects: placed {g['placed']}, empty {g['empty']}, rejected {g['rejected']}, resampled {g['resampled']}")
print(f"{'stage':<22}{'s/scene':>10}{'s/object':>10}{'paper s/scene':>15}{'paper s/object':>16}")
print(f"{'diffusion generation':<22}{g['seconds_per_scene']:>10.2f}{g['seconds_per_object']:>10.2f}{23.15:>15.2f}{2.86:>16.2f}")
print(f"{'CAD retrieval (1 thr)':<22}{ret / sc:>10.2f}{ret / obj:>10.2f}{20.25:>15.2f}{2.50:>16.2f}")
e2e = g['seconds_per_scene'] + ret / sc
print(f"{'end-to-end':<22}{e2e:>10.2f}{e2e * sc / obj:>10.2f}{43.41:>15.2f}{5.37:>16.2f}")
print("metrics:", json.dumps(m["summary"]))
PY
