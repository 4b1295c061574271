#!/usr/bin/env bash
# Generation alone and beside a load, in one run: the shipped bedroom example copied
# into N scenes, `generate` (shipped model, STEPS DDIM steps) with the default threads
# policy (one torch thread a scene, scenes in parallel: util/runtime.h samplingThreads)
# and with fixed settings, each alone and beside two busy processes (a shell loop each).
# Three runnable processes on two cores make 1.5x a fair share for one; the target is
# at most 2x slower per scene beside the load.
#   bench/load.sh [N scenes (default 4)] [WORK (default /tmp/voxscene_bench_load)]
# Env: BUILD_DIR (build/), STEPS (default 10; fewer than the model's, to keep the
#      2-thread row beside the load short), BUSY (busy processes, default 2).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
n="${1:-4}"
work="${2:-/tmp/voxscene_bench_load}"
steps="${STEPS:-10}"
busy="${BUSY:-2}"
bench_build voxscene
rm -rf "$work" && mkdir -p "$work"
python3 - "$root/data/examples/bedroom.json" "$n" "$work/anchors.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); s = a["scenes"][0]
a["scenes"] = [dict(s, scene_id=f"{s['scene_id']}_{k}") for k in range(int(sys.argv[2]))]
json.dump(a, open(sys.argv[3], "w"))
PY
pids=()
load_on() { for ((i = 0; i < busy; ++i)); do sh -c 'while :; do :; done' & pids+=($!); done; sleep 1; }
load_off() { kill "${pids[@]}" 2>/dev/null || true; wait "${pids[@]}" 2>/dev/null || true; pids=(); }
trap load_off EXIT
run() {  # name "global flags" "generate flags"
  local g=() j=()
  read -r -a g <<< "$2"; read -r -a j <<< "$3"
  rm -rf "$work/out"
  "$vs" --quiet "${g[@]}" generate --no-retrieve --anchors "$work/anchors.json" --out "$work/out" --steps "$steps" "${j[@]}" \
    > "$work/$1.json"
}
configs=("default||" "threads 1, jobs 1|--threads 1|--jobs 1" "threads 2, jobs 1|--threads 2|--jobs 1")
for c in "${configs[@]}"; do
  IFS='|' read -r name gflags jflags <<< "$c"
  tag="${name//[ ,]/_}"
  run "alone_$tag" "$gflags" "$jflags"
  load_on; run "load_$tag" "$gflags" "$jflags"; load_off
done
python3 - "$work" "$n" "$busy" "$steps" "${configs[@]}" <<'PY'
import json, os, sys
w, n, busy, steps = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
print(f"generation beside a load: {n} bedrooms (10 objects each), {steps} DDIM steps, {os.cpu_count()} cores, "
      f"{busy} busy processes")
print()
print(f"| {'threads policy':<50} | {'alone, s/scene':>14} | {'beside the load':>15} | {'slowdown':>8} |")
print(f"| {'-'*50} | {'-'*14}: | {'-'*15}: | {'-'*8}: |")
for c in sys.argv[5:]:
    name, gflags, jflags = c.split("|")
    flags = " ".join(x for x in (gflags, jflags) if x)
    tag = name.replace(" ", "_").replace(",", "_")
    a, l = (json.load(open(f"{w}/{k}_{tag}.json")) for k in ("alone", "load"))
    sa, sl = a["seconds"] / n, l["seconds"] / n
    label = name + (f" ({flags})" if flags else " (1 torch thread a scene, --jobs = cores)")
    print(f"| {label:<50} | {sa:>14.2f} | {sl:>15.2f} | {sl / sa:>7.2f}x |")
PY
