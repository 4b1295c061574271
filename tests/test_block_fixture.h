// Hand-made instance grids for the block tests and the block bench: boxes of voxels on a
// 0.1 m lattice.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "voxscene/geometry/box.h"
#include "voxscene/voxel/instance_grid.h"

namespace block_fixture {

inline constexpr float kS = 0.1f;  // metres a voxel

// Sets the voxels [lo, hi) of `g` to instance `id` of class `cls`.
inline void fill(voxscene::InstanceGrid& g, glm::ivec3 lo, glm::ivec3 hi, std::int32_t id, std::int16_t cls) {
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) g.set({x, y, z}, id, cls);
}

// The box of the voxels [lo, hi) of the lattice (angle 0), a double bed.
inline voxscene::Box boxOf(glm::ivec3 lo, glm::ivec3 hi) {
  voxscene::Box b;
  b.position = 0.5f * glm::vec3(lo + hi) * kS;
  b.size = 0.5f * glm::vec3(hi - lo) * kS;
  b.category = "double_bed";
  return b;
}

}  // namespace block_fixture
