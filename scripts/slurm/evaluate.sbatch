#!/usr/bin/env bash
# The merge step after scripts/slurm/generate_array.sbatch: one `evaluate` over the
# result folders all shards wrote, one metrics file, plus the shards' summaries summed.
#   OUT=DIR [METRICS=DIR/metrics.json] [EVALUATE_FLAGS="--gt GT --future F"] \
#     sbatch --dependency=afterok:<array job id> scripts/slurm/evaluate.sbatch
#SBATCH --job-name=voxscene-evaluate
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --output=voxscene-evaluate-%j.log
set -euo pipefail
vs="${VOXSCENE:-voxscene}"
: "${OUT:?OUT: the result folder the shards wrote}"
metrics="${METRICS:-$OUT/metrics.json}"
read -r -a extra <<< "${EVALUATE_FLAGS:-}"
"$vs" --quiet evaluate --results "$OUT" --out "$metrics" "${extra[@]}" > /dev/null
python3 - "$OUT" "$metrics" <<'PY'
import glob, json, sys
out, metrics = sys.argv[1], sys.argv[2]
shards = sorted(glob.glob(f"{out}/.shard_*.json"))
total = {}
for s in shards:
    for k, v in json.load(open(s)).items():
        if isinstance(v, int):
            total[k] = total.get(k, 0) + v
m = json.load(open(metrics))["summary"]
print(json.dumps({"shards": len(shards), "generate": total, "metrics": metrics,
                  "scenes": m.get("scenes"), "I_p": m.get("I_p"), "OR": m.get("OR"), "R_o": m.get("R_o")}))
PY
