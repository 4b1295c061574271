#!/usr/bin/env bash
# The paper's tables on our synthetic test splits: for each room type and noisy-anchor
# profile, the upstream baseline (the anchors themselves with size-based retrieval:
# gt-result --anchors + retrieve --method size) against ours (generate with the shipped
# model + Soft Chamfer retrieval), both scored by `evaluate --gt` against the ground
# truth; printed as markdown laid out like Tables 1 (3D-FRONT), 3 (M3D-Shelf) and the
# ablation rows of Table 4.
#   scripts/paper_tables.sh [WORK (default out/tables)]
# Env:
#   ROOMS     room types (default "bedroom livingroom diningroom shelf")
#   PROFILES  anchor profiles (default "jitter heavy")
#   SHARD     i/n: every n-th test scene (default 0/1 = the whole test split)
#   INCEPTION an Inception TorchScript file: adds FID and KID (image_metrics.h says how
#             to get one); without it those columns print "-"
#   ABLATIONS folder with model packages or train-ldm runs named no_sdf_head,
#             no_anchor_shift, no_pending (bedroom models trained with the matching
#             --no-* flag); rows without a model print "not trained"
#   VOXSCENE  the binary (default build/voxscene); THREADS (default: all cores)
# The test splits are the held-out scenes of the very synth runs the shipped models were
# trained on (scripts/train_models.sh: same counts and seed), so no test scene was seen.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work=${1:-out/tables}
B=${VOXSCENE:-$root/build/voxscene}
T=${THREADS:-0}
rooms=${ROOMS:-bedroom livingroom diningroom shelf}
profiles=${PROFILES:-jitter heavy}
shard=${SHARD:-0/1}
cad=$root/data/cad
mkdir -p "$work"
[[ -f $cad/model_info.json ]] || $B assets import-sh3d --out "$cad"
idx=$work/cad.vsidx
[[ -f $idx ]] || $B --quiet --threads "$T" assets index --future "$cad" --config "$root/configs/room_cpu.json" --out "$idx"
inc=(); [[ -n ${INCEPTION:-} ]] && inc=(--inception "$INCEPTION")

count_of() { case $1 in bedroom) echo 1200 ;; livingroom|diningroom) echo 600 ;; shelf) echo 400 ;; esac; }
config_of() { [[ $1 == shelf ]] && echo "$root/configs/shelf_cpu.json" || echo "$root/configs/room_cpu.json"; }

# evaluate_run NAME RESULTS: scores a result folder set against the room's ground truth.
evaluate_run() {
  $B --quiet --threads "$T" evaluate --results "$2" --gt "$d/gt" --future "$d/synth/future" "${inc[@]}" \
    --out "$d/$1.metrics.json" > /dev/null
}

for room in $rooms; do
  d=$work/$room
  cfg=$(config_of "$room")
  # The synth run of the shipped model's training data; its test split, sharded.
  [[ -f $d/synth/splits.json ]] || $B --quiet synth --room-type "$room" --count "$(count_of "$room")" --seed 1 \
    --future "$cad" --out "$d/synth"
  if [[ ! -f $d/splits_shard.json ]]; then
    python3 - "$d" "$shard" <<'PY'
import json, os, shutil, sys
d, (i, n) = sys.argv[1], map(int, sys.argv[2].split("/"))
s = json.load(open(f"{d}/synth/splits.json"))
s["test"] = s["test"][i::n]
os.makedirs(f"{d}/test_houses", exist_ok=True)
for sid in s["test"]:
    shutil.copy(f"{d}/synth/houses/{sid.split('_')[0]}.json", f"{d}/test_houses/")
json.dump(s, open(f"{d}/splits_shard.json", "w"), indent=1)
PY
  fi
  $B --quiet --threads "$T" --config "$cfg" voxelize --front "$d/test_houses" --future "$d/synth/future" \
    --room-type "$room" --out "$d/rooms" > /dev/null
  [[ -d $d/gt ]] || $B --quiet gt-result --grid "$d/rooms" --out "$d/gt" > /dev/null
  for p in $profiles; do
    anchors=$d/synth/anchors/$p.json
    # Baseline: the anchors, size retrieval.
    if [[ ! -f $d/base_$p.metrics.json ]]; then
      rm -rf "$d/base_$p"
      $B --quiet gt-result --grid "$d/rooms" --anchors "$anchors" --out "$d/base_$p" > /dev/null
      $B --quiet --threads 1 retrieve --result "$d/base_$p" --index "$idx" --method size > /dev/null
      evaluate_run "base_$p" "$d/base_$p"
    fi
    # Ours: generate + Soft Chamfer retrieval (with and without style clustering).
    if [[ ! -f $d/ours_$p.metrics.json ]]; then
      $B --quiet --threads "$T" generate --anchors "$anchors" --split-file "$d/splits_shard.json" \
        --out "$d/ours_$p" --retrieve "$idx" > "$d/ours_$p.generate.json"
      evaluate_run "ours_$p" "$d/ours_$p"
    fi
    if [[ ! -f $d/ours_nostyle_$p.metrics.json ]]; then
      rm -rf "$d/ours_nostyle_$p" && cp -r "$d/ours_$p" "$d/ours_nostyle_$p"
      $B --quiet --threads 1 retrieve --result "$d/ours_nostyle_$p" --index "$idx" --no-style-cluster > /dev/null
      evaluate_run "ours_nostyle_$p" "$d/ours_nostyle_$p"
    fi
    # Beyond the paper: retrieval that avoids what is already placed.
    if [[ ! -f $d/ours_ca_$p.metrics.json ]]; then
      rm -rf "$d/ours_ca_$p" && cp -r "$d/ours_$p" "$d/ours_ca_$p"
      $B --quiet --threads 1 retrieve --result "$d/ours_ca_$p" --index "$idx" --collision-aware > /dev/null
      evaluate_run "ours_ca_$p" "$d/ours_ca_$p"
    fi
    # Ablation models (bedrooms only, where given).
    if [[ $room == bedroom && -n ${ABLATIONS:-} ]]; then
      for ab in no_sdf_head no_anchor_shift no_pending; do
        [[ -e ${ABLATIONS}/$ab && ! -f $d/${ab}_$p.metrics.json ]] || continue
        $B --quiet --threads "$T" generate --anchors "$anchors" --split-file "$d/splits_shard.json" \
          --model "${ABLATIONS}/$ab" --out "$d/${ab}_$p" --retrieve "$idx" > /dev/null
        evaluate_run "${ab}_$p" "$d/${ab}_$p"
      done
    fi
  done
done

python3 - "$work" "$rooms" "$profiles" "$shard" "$(git -C "$root" rev-parse --short HEAD)" <<'PY'
import json, os, sys
work, rooms, profiles, shard, commit = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4], sys.argv[5]
def load(room, name):
    f = f"{work}/{room}/{name}.metrics.json"
    return json.load(open(f))["summary"] if os.path.exists(f) else None
def fmt(s, key, digits=2, scale=1.0):
    if s is None or key not in s: return "-"
    return f"{s[key] * scale:.{digits}f}"
names = {"bedroom": "Bedroom", "livingroom": "Living room", "diningroom": "Dining room"}
print(f"Synthetic test splits (`SHARD={shard}`), commit `{commit}`. I_p and OR x 10^3; KID x 10^3.\n")
for p in profiles:
    rr = [r for r in rooms if r != "shelf"]
    if rr:
        print(f"### Table 1 layout: rooms, `{p}` anchors\n")
        head = "| method | " + " | ".join(f"{names[r]} FID | I_p | OR | CD" for r in rr) + " |"
        print(head); print("|" + " --- |" * (1 + 4 * len(rr)))
        for label, name in (("anchors + size retrieval", f"base_{p}"), ("**ours**", f"ours_{p}"),
                            ("ours + collision-aware retrieval", f"ours_ca_{p}")):
            cells = []
            for r in rr:
                s = load(r, name)
                cells += [fmt(s, "FID"), fmt(s, "I_p"), fmt(s, "OR"), fmt(s, "CD")]
            print(f"| {label} | " + " | ".join(cells) + " |")
        print()
        print(f"Beside it (`{p}`): out of the floor, distribution and ground truth\n")
        print("| room | method | R_o | R_vo | KL | KID | gt_iou | gt_top1 | centre err (m) | scenes |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for r in rr:
            for label, name in (("anchors", f"base_{p}"), ("ours", f"ours_{p}"), ("ours + c.-a.", f"ours_ca_{p}")):
                s = load(r, name)
                print(f"| {names[r]} | {label} | {fmt(s, 'R_o', 3)} | {fmt(s, 'R_vo', 4)} | {fmt(s, 'KL', 4)} | "
                      f"{fmt(s, 'KID', 2, 1e3)} | {fmt(s, 'gt_iou', 3)} | {fmt(s, 'gt_top1', 3)} | "
                      f"{fmt(s, 'gt_centre_error', 3)} | {fmt(s, 'scenes', 0)} |")
        print()
    if "shelf" in rooms:
        print(f"### Table 3 layout: shelves, `{p}` anchors\n")
        print("| method | R_o | R_f | R_s | OR | I_p | gt_iou | gt_top1 | scenes |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for label, name in (("anchors + size retrieval", f"base_{p}"), ("**ours**", f"ours_{p}"),
                            ("ours + collision-aware retrieval", f"ours_ca_{p}")):
            s = load("shelf", name)
            print(f"| {label} | {fmt(s, 'R_o', 3)} | {fmt(s, 'R_f', 3)} | {fmt(s, 'R_s', 3)} | {fmt(s, 'OR')} | "
                  f"{fmt(s, 'I_p')} | {fmt(s, 'gt_iou', 3)} | {fmt(s, 'gt_top1', 3)} | {fmt(s, 'scenes', 0)} |")
        print("\nS_r, S_l, S_c (the LLM scores) need an external evaluator: `evaluate --llm-bundle DIR`.\n")
    if "bedroom" in rooms:
        print(f"### Table 4 layout: ablations, bedrooms, `{p}` anchors\n")
        print("| setting | FID | I_p | OR | gt_iou |")
        print("| --- | --- | --- | --- | --- |")
        for label, name in (("full", f"ours_{p}"), ("w/o SDF head", f"no_sdf_head_{p}"),
                            ("w/o anchor shifting", f"no_anchor_shift_{p}"), ("w/o pending anchors", f"no_pending_{p}"),
                            ("w/o style cluster", f"ours_nostyle_{p}")):
            s = load("bedroom", name)
            if s is None:
                print(f"| {label} | not trained | | | |"); continue
            print(f"| {label} | {fmt(s, 'FID')} | {fmt(s, 'I_p')} | {fmt(s, 'OR')} | {fmt(s, 'gt_iou', 3)} |")
        print()
PY
