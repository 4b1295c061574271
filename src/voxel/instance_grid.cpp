#include "voxscene/voxel/instance_grid.h"

#include <algorithm>

namespace voxscene {

InstanceGrid::InstanceGrid(const Lattice& lattice, glm::ivec3 lo, glm::ivec3 dims)
    : lattice_(lattice), ids_(lo, dims, kFree), classes_(lo, dims, kNoClass) {}

void InstanceGrid::set(const glm::ivec3& ijk, std::int32_t id, std::int16_t cls) {
  VOX_CHECK(contains(ijk));
  ids_.at(ijk) = id;
  classes_.at(ijk) = cls;
}

std::size_t InstanceGrid::writeExclusive(const OccupancyGrid& occ, std::int32_t id, std::int16_t cls) {
  // Claim free voxels only, where both grids are.
  std::size_t claimed = 0;
  forEachShared(occ, ids_, [&](const glm::ivec3& p) {
    if (!occ.at(p)) return;
    std::int32_t& cell = ids_.at(p);
    if (cell != kFree) return;
    cell = id;
    classes_.at(p) = cls;
    ++claimed;
  });
  return claimed;
}

std::size_t InstanceGrid::count(std::int32_t id) const {
  return static_cast<std::size_t>(std::count(ids_.data.begin(), ids_.data.end(), id));
}

}  // namespace voxscene
