// How many cores this process may run on: its CPU affinity (what Slurm, taskset or a
// container grant), not the machine's count, so that "one a core" defaults do not
// oversubscribe a node shared by several jobs.
#pragma once

namespace voxscene {

// sched_getaffinity's count; std::thread::hardware_concurrency() where that fails; >= 1.
int availableCores();

// `threads` where > 0, else availableCores().
inline int threadsOr(int threads) { return threads > 0 ? threads : availableCores(); }

}  // namespace voxscene
