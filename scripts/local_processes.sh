# Sourced by the scripts that stand in for Slurm with local processes
# (run_shards_local.sh, run_train_local.sh): root (the repository), VOXSCENE (default
# build/voxscene, exported to the sbatch scripts), n (N, default 2 processes), and
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export VOXSCENE="${VOXSCENE:-$root/build/voxscene}"
n="${N:-2}"

# wait_all WHAT LOG_PREFIX PID...: waits for every PID (process i writes LOG_PREFIX<i>.log);
# for each that failed, names it and shows its log's tail; returns 1 if any failed.
wait_all() {
  local what="$1" log="$2" failed=0 i=0 pid
  shift 2
  for pid in "$@"; do
    if ! wait "$pid"; then
      echo "$what $i/$#: failed:" >&2
      tail -5 "$log$i.log" >&2
      failed=1
    fi
    i=$((i + 1))
  done
  return "$failed"
}
