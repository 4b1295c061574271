// Resource limits checked before anything big is allocated, so that an absurd input
// (a 1e6 m floor, --voxel-size 1e-9, --resolution 1500) is refused with exit 1 and a
// message naming it, instead of ending in std::bad_alloc or swapping the machine.
// Process-wide; the CLI sets them from --max-memory-gb and --max-extent.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "voxscene/error.h"

namespace voxscene {

// A request for more memory or space than the limits allow.
class LimitError : public Error {
 public:
  using Error::Error;
};

struct ResourceLimits {
  double max_memory_gb = 8.0;     // one grid, image, tensor, inflated zip entry or decoded array
  float max_extent = 50.f;        // metres: a room's floor side or height, an object's full size,
                                  // an object's distance from its room's centre
  double max_input_mb = 1024.0;   // one input file read whole (anchors, JSON, pickles, archives)
  std::size_t max_objects = 2000; // objects (or structure pieces) of one scene
};

// The limits in force (defaults until the CLI sets them).
ResourceLimits& resourceLimits();

// Throws LimitError when `bytes` exceed the memory budget: "<what> would need 12.3 GB,
// over the budget of 8 GB (--max-memory-gb raises it)".
void checkMemoryBudget(double bytes, const std::string& what);

// Throws LimitError naming `path` when a file of `bytes` is over max_input_mb.
void checkInputSize(double bytes, const std::string& path);

// The same for a grid of nx * ny * nz cells of `bytes_per_cell` (doubles, so that
// counts computed from absurd extents cannot overflow before the check).
void checkGridBudget(double nx, double ny, double nz, double bytes_per_cell, const std::string& what);

}  // namespace voxscene
