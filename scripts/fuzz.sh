#!/usr/bin/env bash
# Builds the libFuzzer targets of the readers (fuzz/: clang-14, ASan + UBSan) in
# build-fuzz/ and runs each for SECONDS (default 20) from its seed corpus, one after
# the other (two shared cores). Exits non-zero when any target reports a crash, a
# non-voxscene exception, a leak, UB, a hang (over 10 s for one input) or an
# allocation over 512 MB; the input that did it is kept in build-fuzz/artifacts/.
# New inputs accumulate in build-fuzz/corpus/, so later runs start where this one ended.
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-20}
build=$root/build-fuzz

if [[ ! -f $build/build.ninja ]]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVOXSCENE_FUZZ=ON
fi
ninja -C "$build" -j"${VOXSCENE_JOBS:-2}"

# Seeds: the repository's small fixtures, and what make_seeds writes for the formats
# that have no fixture file (npz, npy members, objects.json, an asset index); the VDB seeds
# come from the main build.
seeds=$build/seeds
rm -rf "$seeds" "$build/artifacts" "$build/logs" "$build/tmp"
mkdir -p "$seeds/anchors" "$seeds/obj" "$seeds/pickle" "$seeds/prompt" "$seeds/vdb" "$build/artifacts" "$build/logs" "$build/tmp"
cp data/examples/*.json tests/data/upstream/*.json "$seeds/anchors/"
cp tests/data/upstream/*.pkl "$seeds/pickle/"
"$build/fuzz/make_seeds" "$seeds"
cp data/examples/shelf_body.obj "$seeds/obj/"
printf 'Condition:\nRoom Type: bedroom\nRoom Size: max length 270px, max width 252px\n' >"$seeds/prompt/release"
printf 'Room Size: max length 3.5m, max width 4m' >"$seeds/prompt/metres"
# VDB seeds: an occupancy grid and an instance grid the main build writes, and the same
# cut short (the main build is there in CI: setup.sh runs first).
if [[ -x build/voxscene ]]; then
  build/voxscene -q voxelize-mesh data/examples/shelf_body.obj --resolution 12 --out "$seeds/vdb/occupancy.vdb" >/dev/null
  head -c 300 "$seeds/vdb/occupancy.vdb" >"$seeds/vdb/truncated.vdb"
fi
for obj in tests/data/front_tiny/future/*/raw_model.obj; do
  # An OBJ, the marker line, its MTL: the input layout of fuzz_obj.
  { cat "$obj"; printf '\n#voxscene-fuzz-mtl\n'; cat "$(dirname "$obj")/model.mtl"; } \
    >"$seeds/obj/$(basename "$(dirname "$obj")").obj"
done

# target  seed folder  dictionary
targets=(
  "fuzz_anchors anchors json.dict"
  "fuzz_npz npz npy.dict"
  "fuzz_npy npy npy.dict"
  "fuzz_pickle pickle npy.dict"
  "fuzz_obj obj obj.dict"
  "fuzz_result result json.dict"
  "fuzz_asset_index asset_index json.dict"
  "fuzz_layoutgpt_prompt prompt none"
  "fuzz_vdb vdb none"
)
failed=()
for entry in "${targets[@]}"; do
  read -r target seed dict <<<"$entry"
  dict_flag=()
  [[ $dict == none ]] || dict_flag=(-dict="$root/fuzz/$dict")
  corpus=$build/corpus/$target
  mkdir -p "$corpus"
  log=$build/logs/$target.log
  # Absolute paths throughout: fuzz_asset_index changes directory around each read.
  lsan=""
  [[ $target == fuzz_vdb ]] && lsan="suppressions=$root/fuzz/openvdb_leaks.supp"  # the file says why
  if TMPDIR=$build/tmp ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 LSAN_OPTIONS=$lsan \
    "$build/fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 \
      "${dict_flag[@]}" -artifact_prefix="$build/artifacts/$target-" -print_final_stats=1 \
      "$corpus" "$seeds/$seed" >"$log" 2>&1; then
    echo "fuzz: $target: clean, $(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$') inputs in ${seconds}s"
  else
    echo "fuzz: $target: FAILED (log $log, input in $build/artifacts/):"
    grep -E 'ERROR|runtime error|voxscene fuzz:|SUMMARY|Test unit written' "$log" | head -n 8 | sed 's/^/  /'
    failed+=("$target")
  fi
done
if ((${#failed[@]})); then
  echo "fuzz: ${#failed[@]} target(s) failed: ${failed[*]}"
  exit 1
fi
echo "fuzz: all ${#targets[@]} targets clean"
