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

// Applies the settings; `threads` <= 0 means one per hardware thread. Idempotent.
void applyRuntimeSettings(int threads = 0);

// What is in force now (call after applyRuntimeSettings).
RuntimeReport runtimeReport();

}  // namespace voxscene
