# Sourced by the bench scripts. Sets root (the repository), build (BUILD_DIR, default
# build/) and vs (the CLI there); bench_build TARGET... configures a Release build folder
# where there is none and builds the targets (progress on stderr, stdout stays the table).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
vs="$build/voxscene"
bench_build() {
  if [[ ! -f "$build/build.ninja" ]]; then
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  ninja -C "$build" "$@" >&2
}
