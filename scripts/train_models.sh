#!/usr/bin/env bash
# Retrains the shipped models (data/models) from scratch with the project's own commands
# on its own synthetic data, evaluates them and exports the packages:
#   scripts/train_models.sh [bedroom|livingdining|shelf|all (default)] [OUT (default data/models)]
# Data goes to data/gen/<name>, runs to runs/<name>; every step resumes, so a stopped
# run continues where it was. RES=64 trains at the paper's resolution instead
# (configs/room64_cpu.json, shelf64_cpu.json: the paper's 64^3 blocks, pitch and U-Net
# width, at the 32^3 runs' learning rate, not the paper's 1e-5 for 450 GPU epochs; data, runs and the default
# OUT get a _64 suffix so both resolutions can live side by side). Times on 2 cores: bedroom ~1 h 45 min, livingdining
# ~1 h 15 min (its VQ-VAE starts from the bedroom one), shelf ~1 h.
# Env: VOXSCENE (binary, default build/voxscene), THREADS (default 2), VQ_START (for
# livingdining: a model package whose VQ-VAE stands in for the bedroom run, e.g.
# data/models/bedroom: its float16 weights with a fresh optimizer, ~30 min saved).
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
res=${RES:-32}
case $res in
  32) sfx="" room_cfg=configs/room_cpu.json shelf_cfg=configs/shelf_cpu.json ;;
  64) sfx=_64 room_cfg=configs/room64_cpu.json shelf_cfg=configs/shelf64_cpu.json ;;
  *) echo "RES=$res: only 32 and 64 are configured" >&2; exit 1 ;;
esac
out=${2:-data/models$sfx}
B=${VOXSCENE:-build/voxscene}
T=${THREADS:-2}
[ -d data/cad ] || $B assets import-sh3d --out data/cad

# train NAME CONFIG ROOM_TYPES VQ_STEPS LDM_STEPS [VQ_INIT_RUN]
train() {
  local name=$1 cfg=$2 types=$3 vq_steps=$4 ldm_steps=$5 vq_init=${6:-}
  local data=data/gen/$name$sfx/blocks vq=runs/vq_$name$sfx ldm=runs/ldm_$name$sfx val=runs/val_$name$sfx
  # A VQ-VAE may start from another run (living/dining rooms from the bedroom one).
  if [[ -n $vq_init && ! -f $vq/checkpoint.pt ]]; then mkdir -p "$vq" && cp "$vq_init"/checkpoint.pt "$vq_init"/log.jsonl "$vq"/ && cp "$vq_init"/commands.txt "$vq"/ 2>/dev/null || true; fi
  $B --threads "$T" --config "$cfg" train-vqvae --data "$data" --out "$vq" --steps "$vq_steps" --resume
  $B --threads "$T" --config "$cfg" train-ldm --data "$data" --vqvae "$vq" --out "$ldm" --steps "$ldm_steps" --resume
  mkdir -p "$val"
  $B --threads "$T" eval-vqvae --model "$vq" --data "$data" --max-blocks 400 > "$val/eval_vqvae.json"
  $B --threads "$T" eval-ldm --model "$ldm" --data "$data" --profile jitter --max-blocks 200 \
    > "$val/eval_ldm_jitter.json"
  local rt=()
  IFS=+ read -ra ts <<< "$types"
  for t in "${ts[@]}"; do rt+=(--room-type "$t"); done
  $B export-model --ldm "$ldm" --vqvae "$vq" --out "$out/$name" "${rt[@]}" \
    --validation "$val/eval_vqvae.json" --validation "$val/eval_ldm_jitter.json"
}

# livingdining needs the bedroom blocks for its VQ-VAE's start, unless VQ_START gives one.
if [[ $which == bedroom || $which == all || ($which == livingdining && -z ${VQ_START:-}) ]]; then
  bash scripts/make_blocks.sh bedroom 1200 data/gen/bedroom$sfx $room_cfg
  [[ $which == livingdining ]] || train bedroom $room_cfg bedroom 2200 5000
fi
if [[ $which == livingdining || $which == all ]]; then
  bash scripts/make_blocks.sh livingroom+diningroom 600 data/gen/livingdining$sfx $room_cfg
  # The VQ-VAE fine-tunes the bedroom one (train it first: 2200 steps), or VQ_START's.
  if [[ -n ${VQ_START:-} ]]; then
    if [[ ! -f runs/vq_bedroom$sfx/checkpoint.pt ]]; then
      mkdir -p runs/vq_bedroom$sfx && cp "$VQ_START"/vqvae.pt runs/vq_bedroom$sfx/checkpoint.pt && : > runs/vq_bedroom$sfx/log.jsonl
    fi
  else
    $B --threads "$T" --config $room_cfg train-vqvae --data data/gen/bedroom$sfx/blocks --out runs/vq_bedroom$sfx \
      --steps 2200 --resume
  fi
  train livingdining $room_cfg livingroom+diningroom 3000 3000 runs/vq_bedroom$sfx
fi
if [[ $which == shelf || $which == all ]]; then
  bash scripts/make_blocks.sh shelf 400 data/gen/shelf$sfx $shelf_cfg
  train shelf $shelf_cfg shelf 1500 2500
fi
