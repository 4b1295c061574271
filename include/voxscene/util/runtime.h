// Process-wide settings that make libtorch fast on this kind of CPU (see LIBS.md):
// explicit thread count, OpenBLAS behind libblas.so.3, and glibc malloc tuned so big
// tensors are not handed back to the OS (page faults are very slow on these VMs).
#pragma once

#include <string>

namespace voxscene {

struct RuntimeReport {
  int torch_threads = 0;        // torch::get_num_threads() after applying
  int hardware_threads = 0;     // std::thread::hardware_concurrency()
  std::string blas_library;     // resolved path of libblas.so.3
  bool blas_is_openblas = false;
  bool malloc_tuned = false;    // mallopt(M_MMAP_MAX, 0) and M_TRIM_THRESHOLD applied
  std::string torch_version;
  bool cuda_available = false;
  std::string toString() const;
};

// Applies the settings; `threads` <= 0 means one per available core (util/cores.h: the
// process's CPU affinity, so a Slurm allocation, not the node). Idempotent.
void applyRuntimeSettings(int threads = 0);

// The threads policy of sequential sampling (generate, demo), measured by bench/load.sh:
// batch-1 steps on small latents hardly feed two threads, and fork-join threads
// collapse beside other processes (a bedroom: 8.5 s alone, 271 s beside two busy
// processes at 2 threads; 11.2 s and 14.8 s at 1). So one torch thread a scene and
// scenes in parallel: `threads` <= 0 gives 1; `jobs` <= 0 gives one a core left over
// (availableCores() / torch threads, at least 1). Given values are kept.
struct SamplingThreads {
  int torch_threads = 1;
  int jobs = 1;
};
SamplingThreads samplingThreads(int threads, int jobs);

// What is in force now (call after applyRuntimeSettings).
RuntimeReport runtimeReport();

}  // namespace voxscene
