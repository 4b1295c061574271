#include "voxscene/util/limits.h"

#include <cmath>
#include <cstdio>

namespace voxscene {

ResourceLimits& resourceLimits() {
  static ResourceLimits limits;
  return limits;
}

void checkMemoryBudget(double bytes, const std::string& what) {
  const double budget = resourceLimits().max_memory_gb * 1e9;
  if (std::isfinite(bytes) && bytes <= budget) return;
  char buf[160];
  if (std::isfinite(bytes) && bytes < 1e18)
    std::snprintf(buf, sizeof buf, " would need %.3g GB, over the memory budget of %g GB (--max-memory-gb raises it)",
                  bytes / 1e9, resourceLimits().max_memory_gb);
  else
    std::snprintf(buf, sizeof buf, " would need more memory than exists (budget %g GB, --max-memory-gb)",
                  resourceLimits().max_memory_gb);
  throw LimitError(what + buf);
}

void checkInputSize(double bytes, const std::string& path) {
  if (bytes <= resourceLimits().max_input_mb * 1e6) return;
  char buf[160];
  std::snprintf(buf, sizeof buf, ": %.4g MB, over the input limit of %g MB (--max-input-mb raises it)", bytes / 1e6,
                resourceLimits().max_input_mb);
  throw LimitError(path + buf);
}

void checkGridBudget(double nx, double ny, double nz, double bytes_per_cell, const std::string& what) {
  // Every DenseGrid comes through here: nothing is formatted unless it is refused.
  const double bytes = nx * ny * nz * bytes_per_cell;
  if (std::isfinite(bytes) && bytes <= resourceLimits().max_memory_gb * 1e9) return;
  char dims[96];
  std::snprintf(dims, sizeof dims, " (%.4g x %.4g x %.4g cells)", nx, ny, nz);
  checkMemoryBudget(bytes, what + dims);
}

}  // namespace voxscene
