#!/usr/bin/env bash
# Times `voxscene synth` (layouts, voxel checks, houses, CAD folder, noisy anchors) and
# prints one JSON line a room type with scenes/s. Builds the CLI if needed.
#   bench/synth.sh [COUNT=100] [ROOM_TYPES="bedroom livingroom diningroom shelf"]
# CAD (default data/cad, made by the README set-up: assets import-sh3d), THREADS (default 2), BUILD_DIR
# (default build/) and OUT (default a temporary folder, removed) may be set.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
count="${1:-100}"
types="${2:-bedroom livingroom diningroom shelf}"
cad="${CAD:-$root/data/cad}"
threads="${THREADS:-2}"
bench_build voxscene
out="${OUT:-$(mktemp -d)}"
trap '[[ -z "${OUT:-}" ]] && rm -rf "$out"' EXIT
for t in $types; do
  start=$(date +%s.%N)
  "$build/voxscene" synth --room-type "$t" --count "$count" --seed 1 --threads "$threads" \
    --future "$cad" --out "$out/$t" --quiet >/dev/null
  end=$(date +%s.%N)
  python3 - "$t" "$count" "$start" "$end" "$threads" "$out/$t/synth.json" <<'PY'
import json, sys
t, n, a, b, th, info = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
s = json.load(open(info))["stats"]
wall = b - a
print(json.dumps({"room_type": t, "scenes": n, "threads": th, "seconds": round(wall, 2),
                  "scenes_per_s": round(n / wall, 2), "objects_per_scene": s["objects_per_scene_mean"],
                  "est_1000_scenes_s": round(1000 * wall / n, 1)}))
PY
done
