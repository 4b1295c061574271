#!/usr/bin/env bash
# One table of the project's speed and memory, next to the paper's Table S2 (M3D-Shelf,
# one RTX 4090), its training table (peak memory, time per step) and SceneWeaver's
# Table S3. Everything runs here, on the shipped models (data/models) and on synthetic
# scenes the models never saw (seed 99):
#   - voxelization: bench/voxelize.sh (72 catalog models, 64 voxels, 1 thread), median ms;
#   - block cache: bench/blocks.sh (K = 32, 1 thread), us/block to extract, encode, decode;
#   - generation: `generate` on N shelves and N bedrooms (jitter anchors), s/object,
#     s/scene, peak RSS, and the wall time per object one scene a worker and with
#     --batch-scenes 8 (throughput); 64^3 sampling per object at batch 1 (latency) and
#     in batches of 8 (throughput); retrieval: `retrieve` on those results, 1 thread, ms/object;
#     end to end = generation + retrieval per scene; `simulate` on those results (MuJoCo,
#     2 s of settling, one thread): s/scene with the objects and boxes a scene, stable share,
#     and two scenes at once on two cores (--jobs 2: wall time / scenes);
#   - training: 10 steps of train-vqvae and train-ldm with the CPU defaults
#     (configs/shelf_cpu.json) and with the paper's 64^3 settings
#     (configs/paper_shelf.json: 4 steps of batch 4, the paper's), peak RSS and s/step.
#   bench/run.sh [N scenes per room type (default 10)] [WORK (default /tmp/voxscene_bench_run)]
# Env: BUILD_DIR (build/), THREADS (torch threads; default: all cores, and for generate the sampling policy), SKIP_PAPER=1
# skips the 64^3 training rows, SKIP_LOAD=1 the rows of generation beside a load (bench/load.sh).
# Run it on an idle machine: timings are noisy under load (except where load is the point).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
n="${1:-10}"
work="${2:-/tmp/voxscene_bench_run}"
threads="${THREADS:-0}"
cad="$root/data/cad"
bench_build voxscene voxscene_bench_voxelize voxscene_bench_blocks voxscene_bench_models
[[ -f "$cad/model_info.json" ]] || "$vs" --quiet assets import-sh3d --out "$cad" >&2
rm -rf "$work" && mkdir -p "$work"
tm() { /usr/bin/time -f "%M %e" -o "$1" "${@:2}"; }  # peak RSS KiB, wall seconds

# Voxelization.
"$build/bench/voxscene_bench_voxelize" > "$work/voxelize.txt"
# The block cache, per block at K = 32.
"$build/bench/voxscene_bench_blocks" --json > "$work/blocks.txt"

# Scenes the shipped models never saw; their retrieval index.
"$vs" --quiet --threads "$threads" assets index --future "$cad" --config "$root/configs/room_cpu.json" \
  --out "$work/cad.vsidx" >&2
for room in shelf bedroom; do
  "$vs" --quiet synth --room-type "$room" --count "$n" --seed 99 --future "$cad" --out "$work/synth_$room" >&2
  tm "$work/gen_$room.time" "$vs" --quiet --threads "$threads" generate --no-retrieve \
    --anchors "$work/synth_$room/anchors/jitter.json" --out "$work/gen_$room" > "$work/gen_$room.json"
  tm "$work/ret_$room.time" "$vs" --quiet --threads 1 retrieve --result "$work/gen_$room" \
    --index "$work/cad.vsidx" > "$work/ret_$room.json"
  "$vs" --quiet --threads 1 simulate "$work/gen_$room" --out "$work/sim_$room.json" > /dev/null
  "$vs" --quiet --threads 2 simulate "$work/gen_$room" --jobs 2 --out "$work/sim2_$room.json" > /dev/null
  # The same scenes, their k-th objects sampled in batches of 8 (batch throughput).
  "$vs" --quiet --threads "$threads" generate --no-retrieve --batch-scenes 8 \
    --anchors "$work/synth_$room/anchors/jitter.json" --out "$work/genb_$room" > "$work/genb_$room.json"
done

# Training memory and time per step: the CPU defaults, then the paper's 64^3 settings.
train_rows() {  # name config steps [batch]
  local name=$1 cfg=$2 steps=$3 d="$work/train_$1" batch=()
  [[ -n "${4:-}" ]] && batch=(--batch "$4")
  "$vs" --quiet --config "$cfg" voxelize --front "$work/synth_shelf/houses" --future "$work/synth_shelf/future" \
    --room-type shelf --out "$d/rooms" >&2
  "$vs" --quiet --config "$cfg" blocks --rooms "$d/rooms" --out "$d/blocks" >&2
  tm "$d/vq.time" "$vs" --quiet --threads "$threads" --config "$cfg" train-vqvae --data "$d/blocks" \
    --out "$d/vq" --steps "$steps" "${batch[@]}" > "$d/vq.json"
  tm "$d/ldm.time" "$vs" --quiet --threads "$threads" --config "$cfg" train-ldm --data "$d/blocks" \
    --vqvae "$d/vq" --out "$d/ldm" --steps "$steps" "${batch[@]}" > "$d/ldm.json"
}
train_rows cpu "$root/configs/shelf_cpu.json" 10
[[ -n "${SKIP_PAPER:-}" ]] || train_rows paper "$root/configs/paper_shelf.json" 4 4  # the paper's batch
# Sampling at the paper's 3D-FRONT resolution (3.75 cm, K = 64; untrained weights: speed
# only), one thread: the threads policy runs one scene a core, so two cores do twice that.
[[ -n "${SKIP_PAPER:-}" ]] || "$build/bench/voxscene_bench_models" --config "$root/configs/paper_3dfront.json" \
  --threads 1 --reps 1 --classes 21 --json > "$work/paper_sampling.txt"

python3 - "$work" "$n" <<'PY'
import json, os, re, sys
w, n = sys.argv[1], int(sys.argv[2])
def rss_s(path):
    kib, sec = open(path).read().split()[-2:]
    return int(kib) / 1024, float(sec)
cpu = "unknown"
for line in open("/proc/cpuinfo"):
    if line.startswith("model name"):
        cpu = line.split(":", 1)[1].strip(); break
load = open("/proc/loadavg").read().split()[0]
print(f"machine: {os.cpu_count()} cores, {cpu}, {os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30:.0f} GiB, load {load} at the end; paper: one RTX 4090")
vox = open(f"{w}/voxelize.txt").read()
m = re.search(r"ours \(flood\+parity\)\s+([\d.]+)", vox)
print()
print(f"| {'stage':<40} | {'ours':>12} | {'paper (Table S2, 4090)':>22} | {'SceneWeaver (S3)':>16} |")
print(f"| {'-'*40} | {'-'*12}: | {'-'*22}: | {'-'*16}: |")
row = lambda a, b, c="", d="": print(f"| {a:<40} | {b:>12} | {c:>22} | {d:>16} |")
row("voxelization, ms/model (64^3, 1 thread)", m.group(1) if m else "?", "", "")
blk = {j["what"]: j["us_per_block"] for j in
       (json.loads(l) for l in open(f"{w}/blocks.txt") if l.startswith("{"))}
us = lambda k: f"{blk[k]:.0f}" if k in blk else "?"
row("block cache us/block (K=32) ext/enc/dec",
    f"{us('extract (SDF included)')}/{us('encode')}/{us('decode')}", "", "")
for room, rooms, paper in (("shelf", "shelves", True), ("bedroom", "bedrooms", False)):
    g = json.load(open(f"{w}/gen_{room}.json"))
    r = json.load(open(f"{w}/ret_{room}.json"))
    grss, gsec = rss_s(f"{w}/gen_{room}.time")
    rrss, rsec = rss_s(f"{w}/ret_{room}.time")
    obj, sc = max(1, g["objects"]), max(1, g["generated"])
    ret_sc = rsec / sc  # the whole retrieve run: index load, meshes, scene.glb export
    label = f"{rooms} ({g['generated']} scenes, {g['objects']} objects)"
    row(f"{label}: generation s/object", f"{g['seconds_per_object']:.2f}", "2.86" if paper else "", "")
    row(f"{rooms}: generation s/scene", f"{g['seconds_per_scene']:.2f}", "23.15" if paper else "", "")
    gb = json.load(open(f"{w}/genb_{room}.json"))
    row(f"{rooms}: generation wall s/object, one scene a worker", f"{g['wall_seconds_per_object']:.2f}", "", "")
    row(f"{rooms}: generation wall s/object, --batch-scenes 8", f"{gb['wall_seconds_per_object']:.2f}", "", "")
    row(f"{rooms}: retrieval ms/object (1 thread, ranking)", f"{r['ms_per_object']:.2f}", "", "")
    row(f"{rooms}: retrieval s/object (1 thread, whole run)", f"{rsec / obj:.3f}", "2.50" if paper else "", "")
    e2e = g["seconds_per_scene"] + ret_sc
    row(f"{rooms}: end to end s/scene", f"{e2e:.2f}", "43.41" if paper else "", "612.14" if paper else "")
    row(f"{rooms}: end to end s/object", f"{e2e * sc / obj:.2f}", "5.37" if paper else "", "107.58" if paper else "")
    row(f"{rooms}: generate peak RSS", f"{grss:.0f} MiB", "", "")
    sim = json.load(open(f"{w}/sim_{room}.json"))
    ss = sim["summary"]
    per = lambda k: sum(x[k] for x in sim["scenes"]) / max(1, len(sim["scenes"]))
    row(f"{rooms}: simulate s/scene ({per('objects'):.1f} objects, {per('boxes'):.0f} boxes)",
        f"{ss['mean_scene_s']:.2f}", "", "")
    row(f"{rooms}: simulate slowest scene s", f"{ss['max_scene_s']:.2f}", "", "")
    s2 = json.load(open(f"{w}/sim2_{room}.json"))["summary"]
    row(f"{rooms}: simulate s/scene on two cores (2 scenes at once, wall / scenes)",
        f"{s2['run_s'] / max(1, s2['scenes']):.2f}", "", "")
    row(f"{rooms}: stable share under gravity", f"{ss['stable_share']:.3f}", "", "")
    row(f"{rooms}: placed / empty / rejected", f"{g['placed']}/{g['empty']}/{g['rejected']}", "", "")
if os.path.exists(f"{w}/paper_sampling.txt"):
    for line in open(f"{w}/paper_sampling.txt"):
        if not (line.startswith("{") and json.loads(line)["what"].startswith("LDM DDIM")):
            continue
        t = json.loads(line)["rate"]
        if "(batch 1)" in line:  # single-scene latency: one object at a time
            row("64^3 (paper_3dfront) DDIM s/object, 1 thread", f"{t:.2f}", "", "")
            row("64^3 DDIM s/object, 2 cores (--jobs 2)", f"{t / 2:.2f}", "2.86", "")
        elif "(batch 8)" in line:  # batch throughput: --batch-scenes 8, the U-Net's batches
            row("64^3 DDIM s/object, batches of 8, 1 thread", f"{t:.2f}", "", "")
            row("64^3 DDIM s/object, 2 cores (--jobs 2 --batch-scenes 8)", f"{t / 2:.2f}", "2.86", "")
for name, label in (("cpu", "CPU defaults (32^3 blocks)"), ("paper", "paper settings (64^3 blocks)")):
    d = f"{w}/train_{name}"
    if not os.path.exists(f"{d}/ldm.time"):
        continue
    for model, paper_mem, paper_step in (("vq", "8.1 GiB", "0.12 s"), ("ldm", "12.8 GiB", "0.45 s")):
        j = json.load(open(f"{d}/{model}.json"))
        rss, sec = rss_s(f"{d}/{model}.time")
        steps = max(1, j["last_step"] - j["first_step"])
        kind = "VQ-VAE" if model == "vq" else "LDM"
        row(f"train {kind}, {label}: peak RSS", f"{rss / 1024:.2f} GiB", paper_mem if name == "paper" else "", "")
        row(f"train {kind}, {label}: s/step", f"{j['seconds'] / steps:.2f}", paper_step if name == "paper" else "", "")
print()
print("Paper rows: Table S2 (M3D-Shelf, 200 scenes, 1,617 objects, one RTX 4090) and the training table")
print("(batch 4 at 64^3, as our paper rows); SceneWeaver: Table S3 (shelf population only). CPU-default rows")
print("use the configs' batches (VQ-VAE 8, LDM 16).")
PY

# Generation beside a load: alone and beside two busy processes, in this same run.
[[ -n "${SKIP_LOAD:-}" ]] || { echo; bash "$root/bench/load.sh" 4 "$work/load"; }
