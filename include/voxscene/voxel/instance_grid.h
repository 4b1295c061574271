// The global instance grid G_o of a room or shelf: per voxel an instance id (0 free,
// -1 structure, i+1 for object i) and a semantic class (-1 none, else an index into
// `class_names`). Dense in memory: the rooms are at most a few million voxels and the
// blocks sample it at random; OpenVDB is the on-disk format (voxel/vdb_io.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "voxscene/voxel/dense_grid.h"

namespace voxscene {

// Thread-safety: concurrent const reads are safe (plain arrays, no cached accessors);
// writes need exclusive access.
class InstanceGrid {
 public:
  static constexpr std::int32_t kFree = 0;
  static constexpr std::int32_t kStructure = -1;
  static constexpr std::int16_t kNoClass = -1;

  InstanceGrid() = default;
  // Covers lattice indices [lo, lo + dims) of `lattice`.
  InstanceGrid(const Lattice& lattice, glm::ivec3 lo, glm::ivec3 dims);

  const Lattice& lattice() const { return lattice_; }
  glm::ivec3 lo() const { return ids_.lo; }
  glm::ivec3 dims() const { return ids_.dims; }
  bool contains(const glm::ivec3& ijk) const { return ids_.contains(ijk); }

  // Instance id / class at a lattice index; outside the grid: `outside` / kNoClass.
  std::int32_t id(const glm::ivec3& ijk, std::int32_t outside = kFree) const { return ids_.get(ijk, outside); }
  std::int16_t cls(const glm::ivec3& ijk) const { return classes_.get(ijk, kNoClass); }

  // Unconditional write (structure, tests).
  void set(const glm::ivec3& ijk, std::int32_t id, std::int16_t cls);
  // Exclusive write-back: claims the voxels of `occ` that are inside the grid and still
  // free; never modifies an occupied voxel. Returns the number of voxels claimed.
  std::size_t writeExclusive(const OccupancyGrid& occ, std::int32_t id, std::int16_t cls);

  std::size_t count(std::int32_t id) const;  // voxels holding `id`
  const DenseGrid<std::int32_t>& ids() const { return ids_; }
  const DenseGrid<std::int16_t>& classes() const { return classes_; }

  std::vector<std::string> class_names;  // semantic labels; the last may be "structure"

 private:
  Lattice lattice_;
  DenseGrid<std::int32_t> ids_;
  DenseGrid<std::int16_t> classes_;
};

}  // namespace voxscene
