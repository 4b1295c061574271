#include "voxscene/util/runtime.h"

#include "voxscene/util/cores.h"

#include <dlfcn.h>
#include <link.h>
#include <malloc.h>
#include <torch/version.h>
#include <ATen/Parallel.h>
#include <ATen/Context.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <sstream>
#include <thread>

namespace voxscene {
namespace {
bool g_malloc_tuned = false;

// The file that libblas.so.3 resolves to through Debian's alternatives.
std::string resolvedBlasPath() {
  char buf[PATH_MAX];
  for (const char* p : {"/usr/lib/x86_64-linux-gnu/libblas.so.3", "/usr/lib/aarch64-linux-gnu/libblas.so.3"}) {
    if (realpath(p, buf)) return buf;
  }
  return "";
}
}  // namespace

void applyRuntimeSettings(int threads) {
  if (!g_malloc_tuned) {
    // Keep big allocations in the heap and never trim it: re-faulting fresh pages
    // costs ~90 ms per 32 MB here.
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    g_malloc_tuned = true;
  }
  const int n = threadsOr(threads);
  at::set_num_threads(n);
}

SamplingThreads samplingThreads(int threads, int jobs) {
  SamplingThreads s;
  s.torch_threads = threads > 0 ? threads : 1;
  const int hw = availableCores();
  s.jobs = jobs > 0 ? jobs : std::max(1, hw / s.torch_threads);
  return s;
}

RuntimeReport runtimeReport() {
  RuntimeReport r;
  r.torch_threads = at::get_num_threads();
  r.hardware_threads = static_cast<int>(std::thread::hardware_concurrency());
  r.blas_library = resolvedBlasPath();
  r.blas_is_openblas = r.blas_library.find("openblas") != std::string::npos;
  r.malloc_tuned = g_malloc_tuned;
  r.torch_version = TORCH_VERSION;
  r.cuda_available = at::hasCUDA();
  return r;
}

std::string RuntimeReport::toString() const {
  std::ostringstream os;
  os << "libtorch " << torch_version << ", threads " << torch_threads << " of "
     << hardware_threads << " hardware threads\n"
     << "BLAS: " << (blas_library.empty() ? "(libblas.so.3 not found)" : blas_library)
     << (blas_is_openblas ? " [OpenBLAS: ok]" : " [not OpenBLAS: 3D convolutions will be slow; install libopenblas0-openmp]")
     << "\n"
     << "malloc: " << (malloc_tuned ? "M_MMAP_MAX=0, M_TRIM_THRESHOLD=1GiB [ok]" : "default [not tuned]")
     << "\n"
     << "OpenMP wait policy: " << (std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "default (spinning)")
     << "\n"
     << "CUDA: " << (cuda_available ? "available" : "not available (CPU build)");
  return os.str();
}

}  // namespace voxscene
