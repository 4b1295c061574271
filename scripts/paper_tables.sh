#!/usr/bin/env bash
# The paper's tables on our synthetic test splits, with the rival rows: for
# each room type and noisy-anchor profile (exact, jitter, heavy, crowd),
#   - the planner's boxes + size retrieval (gt-result --anchors + retrieve --method size),
#   - the non-learned box solver + size retrieval (solve-boxes, then the same),
#   - no model: each object its anchor's box (generate --generator anchor-box), then the
#     same retrieval and placement as ours,
#   - ours with the paper's retrieval (models stretched to their voxels' box, no settle),
#   - ours fitted to the voxels, ours anchor first (a free anchor box is kept, the rest
#     fitted to the voxels) without settle, and with the bounded settle (the default),
# all scored by `evaluate --gt` against the ground truth: collisions (I_p, OR), the floor
# (R_o, R_vo), the share placed and fidelity (median centre error and box/true volume,
# gt_iou); then the per-class size calibration (placed box / true box) and the ablation
# rows of Table 4. FID and KID need an Inception file (INCEPTION); they are in metrics.json.
# Then each run settled under gravity in MuJoCo (`simulate`, where the build has it): the
# stable share and displacements of the ground truth (its true models at the true boxes),
# the planner's boxes, the box solver, no model and ours.
#   scripts/paper_tables.sh [WORK (default out/tables)]
# Env:
#   ROOMS     room types (default "bedroom livingroom diningroom shelf")
#   PROFILES  anchor profiles (default "exact jitter heavy crowd")
#   SHARD     i/n: every n-th test scene (default 0/1 = the whole test split)
#   INCEPTION an Inception TorchScript file: adds FID and KID (image_metrics.h says how
#             to get one); without it those columns print "-"
#   ABLATIONS folder with model packages or train-ldm runs named no_sdf_head,
#             no_anchor_shift, no_pending (bedroom models trained with the matching
#             --no-* flag); rows without a model print "not trained"
#   VARIANTS  the retrieval variants of the generated voxels to run (default
#             "paper fit nosettle nostyle anchors"; "" for the planner, solver and ours rows only)
#   VOXSCENE  the binary (default build/voxscene); THREADS (default: all cores)
# The test splits are the held-out scenes of the very synth runs the shipped models were
# trained on (scripts/train_models.sh: same counts and seed), so no test scene was seen.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work=${1:-out/tables}
B=${VOXSCENE:-$root/build/voxscene}
T=${THREADS:-0}
rooms=${ROOMS:-bedroom livingroom diningroom shelf}
profiles=${PROFILES:-exact jitter heavy crowd}
shard=${SHARD:-0/1}
variants=${VARIANTS-paper fit nosettle nostyle anchors}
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

# simulate_run NAME RESULTS [FLAGS]: settles a result folder set under gravity (MuJoCo).
simulate_run() {
  [[ -f $d/$1.physics.json ]] && return
  $B --help 2>/dev/null | grep -q " simulate " || return 0
  $B --quiet --threads 1 simulate "$2" "${@:3}" --out "$d/$1.physics.json" > /dev/null ||
    echo "paper_tables: simulate $1 failed (its scenes are in $d/$1.physics.json where written)" >&2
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
    if [[ ! -f $anchors ]]; then echo "paper_tables: no $anchors (a synth run older than profile $p); skipped" >&2; continue; fi
    # Baseline: the planner's boxes, size retrieval.
    if [[ ! -f $d/base_$p.metrics.json ]]; then
      rm -rf "$d/base_$p"
      $B --quiet gt-result --grid "$d/rooms" --anchors "$anchors" --out "$d/base_$p" > /dev/null
      $B --quiet --threads 1 retrieve --result "$d/base_$p" --index "$idx" --method size > /dev/null
      evaluate_run "base_$p" "$d/base_$p"
    fi
    # Rival: the non-learned box solver on the planner's boxes, size retrieval.
    if [[ ! -f $d/solver_$p.metrics.json ]] && $B --help 2>/dev/null | grep -c "solve-boxes" > /dev/null; then
      rm -rf "$d/solver_$p"
      $B --quiet solve-boxes --anchors "$anchors" --out "$d/solver_$p.anchors.json" > /dev/null
      $B --quiet gt-result --grid "$d/rooms" --anchors "$d/solver_$p.anchors.json" --out "$d/solver_$p" > /dev/null
      $B --quiet --threads 1 retrieve --result "$d/solver_$p" --index "$idx" --method size > /dev/null
      evaluate_run "solver_$p" "$d/solver_$p"
    fi
    # Ours: generate + Soft Chamfer retrieval, models fitted to their voxels, settled.
    if [[ ! -f $d/ours_$p.metrics.json ]]; then
      $B --quiet --threads "$T" generate --anchors "$anchors" --split-file "$d/splits_shard.json" \
        --out "$d/ours_$p" --retrieve "$idx" --no-views > "$d/ours_$p.generate.json"
      evaluate_run "ours_$p" "$d/ours_$p"
    fi
    # No model: each object its anchor's box (generate --generator anchor-box), then the
    # very retrieval and placement of ours: what the learned model adds is ours - this.
    if [[ ! -f $d/nomodel_$p.metrics.json ]]; then
      $B --quiet --threads "$T" generate --generator anchor-box --anchors "$anchors" \
        --split-file "$d/splits_shard.json" --out "$d/nomodel_$p" --retrieve "$idx" --no-views > "$d/nomodel_$p.generate.json"
      evaluate_run "nomodel_$p" "$d/nomodel_$p"
    fi
    # The same generated voxels through the paper's retrieval (models stretched to the
    # voxels' box, no settle), fitted to the voxels only, anchor first without settle,
    # without style clustering, and always starting from the anchors (never solved).
    for variant in "paper:--no-fit --no-settle" "fit:--no-anchor-first --no-settle" "nosettle:--no-settle" \
      "nostyle:--no-style-cluster" "anchors:--anchor-starts anchors"; do
      [[ " $variants " == *" ${variant%%:*} "* ]] || continue
      name=ours_${variant%%:*}_$p
      [[ -f $d/$name.metrics.json ]] && continue
      rm -rf "$d/$name" && cp -r "$d/ours_$p" "$d/$name"
      # shellcheck disable=SC2086
      $B --quiet --threads 1 --config "$cfg" retrieve --result "$d/$name" --index "$idx" ${variant#*:} > /dev/null
      evaluate_run "$name" "$d/$name"
    done
    # Under gravity: the rows the physics table compares (after the variants copied ours).
    for name in base solver nomodel ours; do [[ -d $d/${name}_$p ]] && simulate_run "${name}_$p" "$d/${name}_$p"; done
    # Ablation models (bedrooms only, where given).
    if [[ $room == bedroom && -n ${ABLATIONS:-} ]]; then
      for ab in no_sdf_head no_anchor_shift no_pending; do
        [[ -e ${ABLATIONS}/$ab && ! -f $d/${ab}_$p.metrics.json ]] || continue
        $B --quiet --threads "$T" generate --anchors "$anchors" --split-file "$d/splits_shard.json" \
          --model "${ABLATIONS}/$ab" --out "$d/${ab}_$p" --retrieve "$idx" --no-views > /dev/null
        evaluate_run "${ab}_$p" "$d/${ab}_$p"
      done
    fi
  done
  # The true models at the true boxes, with the anchors' structure (a shelf's body; gt/ has none).
  [[ -d $d/gt_standing ]] || $B --quiet gt-result --grid "$d/rooms" --anchors "$d/synth/anchors/gt.json" \
    --out "$d/gt_standing" > /dev/null
  simulate_run gt "$d/gt_standing" --future "$d/synth/future"
done

python3 - "$work" "$rooms" "$profiles" "$shard" "$(git -C "$root" rev-parse --short HEAD)" <<'PY'
import json, os, sys
work, rooms, profiles, shard, commit = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4], sys.argv[5]
def load(room, name):
    f = f"{work}/{room}/{name}.metrics.json"
    return json.load(open(f))["summary"] if os.path.exists(f) else None
def fmt(s, key, digits=2, scale=1.0):
    if s is None or s.get(key) is None: return "-"
    return f"{s[key] * scale:.{digits}f}"
def placed(s):
    if s is None or not s.get("gt_pairs"): return "-"
    return f"{(s['gt_pairs'] - s['gt_unplaced']) / s['gt_pairs']:.3f}"
names = {"bedroom": "Bedroom", "livingroom": "Living room", "diningroom": "Dining room", "shelf": "Shelf"}
rows = (("planner boxes + size retrieval", "base"), ("box solver + size retrieval", "solver"),
        ("no model (anchor boxes)", "nomodel"), ("**ours**", "ours"), ("the paper's pipeline", "ours_paper"))
steps = (("paper (`--no-fit --no-settle`)", "ours_paper"), ("fitted to the voxels (`--no-anchor-first --no-settle`)",
         "ours_fit"), ("anchor first + fit (`--no-settle`)", "ours_nosettle"),
         ("always from the anchors (`--anchor-starts anchors`)", "ours_anchors"), ("ours", "ours"))
print(f"Synthetic test splits (`SHARD={shard}`), commit `{commit}`. I_p and OR x 10^3; centre error "
      "and volume ratio are medians over placed objects (placed box vs true box).\n")
for r in rooms:
    shelf = r == "shelf"
    print(f"### {names[r]}\n")
    head = "| anchors | result | I_p | OR | R_o | " + ("" if shelf else "R_vo | ") + \
           "placed | centre err (m) | box/true vol | gt_iou | GT top-1 | chamfer (cm) | CD |" + (" R_f | R_s |" if shelf else "")
    print(head)
    print("|" + " --- |" * (head.count("|") - 1))
    for p in profiles:
        for label, name in rows:
            s = load(r, f"{name}_{p}")
            if s is None: continue
            line = (f"| `{p}` | {label} | {fmt(s, 'I_p')} | {fmt(s, 'OR')} | {fmt(s, 'R_o', 3)} | "
                    + ("" if shelf else f"{fmt(s, 'R_vo', 4)} | ") + f"{placed(s)} | {fmt(s, 'gt_centre_error_median', 3)} | {fmt(s, 'gt_volume_ratio_median', 2)} | "
                    f"{fmt(s, 'gt_iou', 3)} | {fmt(s, 'gt_top1', 3)} | {fmt(s, 'gt_chamfer', 1, 100)} | {fmt(s, 'CD')} |")
            print(line + (f" {fmt(s, 'R_f', 3)} | {fmt(s, 'R_s', 3)} |" if shelf else ""))
    print()
if any(load(r, f"{n}_{p}") for r in rooms for p in profiles for _, n in steps[1:4]):
    print("### The placement's steps: the same generated voxels through each retrieval variant\n")
    print("I_p / OR x 10^3, R_o, centre err (m), box/true vol, gt_iou:\n")
    print("| room | anchors | " + " | ".join(l for l, _ in steps) + " |")
    print("|" + " --- |" * (len(steps) + 2))
    for r in rooms:
        for p in profiles:
            cells = []
            for _, n in steps:
                s = load(r, f"{n}_{p}")
                cells.append("-" if s is None else f"{fmt(s, 'I_p')} / {fmt(s, 'OR')}, {fmt(s, 'R_o', 3)}, "
                             f"{fmt(s, 'gt_centre_error_median', 3)}, {fmt(s, 'gt_volume_ratio_median', 2)}, "
                             f"{fmt(s, 'gt_iou', 3)}")
            if any(c != "-" for c in cells[:-1]): print(f"| {names[r]} | {p} | " + " | ".join(cells) + " |")
    print()
def physics(room, name):
    f = f"{work}/{room}/{name}.physics.json"
    return json.load(open(f))["summary"] if os.path.exists(f) else None
if any(physics(r, "gt") for r in rooms):
    print("### Under gravity: MuJoCo, 2 s (`voxscene simulate`)\n")
    print("A cell: the share of free objects moved < 2 cm and turned < 5° (mean move cm; share dropped = R_f; "
          "share thrown); the ground truth is its true models at the true boxes.\n")
    sim_rows = (("planner + size retrieval", "base"), ("box solver + size retrieval", "solver"),
                ("no model + our placement", "nomodel"), ("**ours**", "ours"))
    print("| room | anchors | ground truth | " + " | ".join(l for l, _ in sim_rows) + " | s/scene (ours) |")
    print("|" + " --- |" * (len(sim_rows) + 4))
    def cell(s):
        if s is None: return "-"
        n, v = max(1, s["free_objects"]), s.get("verdicts", {})
        return (f"{s['stable_share']:.3f} ({100 * s['mean_move']:.1f}; {v.get('dropped', 0) / n:.2f}; "
                f"{v.get('thrown', 0) / n:.2f})")
    for r in rooms:
        for i, p in enumerate(profiles):
            ours = physics(r, f"ours_{p}")
            cells = [cell(physics(r, f"{n}_{p}")) for _, n in sim_rows]
            cells[-1] = f"**{cells[-1]}**" if ours else "-"
            gt = cell(physics(r, "gt")) if i == 0 else "″"
            t = f"{ours['mean_scene_s']:.2f}" if ours else "-"
            print(f"| {names[r].lower()} | {p} | {gt} | " + " | ".join(cells) + f" | {t} |")
    print()
print("### Object size calibration: placed box / true box, per class (paper retrieval, fitted, ours)\n")
print("Median volume ratio, then the median [25th–75th percentile] of the full extents per axis; classes with "
      "at least 10 test objects.\n")
print("| room | class | profile | n | volume | x | y | z |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for r in rooms:
    for p in profiles:
        for variant, tag in (("ours_paper", "paper"), ("ours_fit", "fit"), ("ours", "ours")):
            s = load(r, f"{variant}_{p}")
            if s is None: continue
            for cls, c in sorted(s.get("gt_box_ratio", {}).items()):
                if c["n"] < 10: continue
                ax = " | ".join(f"{c[a][1]:.2f} [{c[a][0]:.2f}–{c[a][2]:.2f}]" for a in "xyz")
                print(f"| {names[r]} | {cls} | {p} ({tag}) | {c['n']} | {c['volume'][1]:.2f} | {ax} |")
print()
if "bedroom" in rooms:
    for p in profiles:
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
