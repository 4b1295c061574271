#include "voxscene/blocks/local_block.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "voxscene/error.h"
#include "voxscene/voxel/distance_transform.h"

namespace voxscene {

std::size_t LocalBlock::count(BlockState s) const {
  return static_cast<std::size_t>(std::count(state.begin(), state.end(), static_cast<std::uint8_t>(s)));
}

float LocalBlock::sdf(std::size_t i) const {
  const int v = sdf_sq[i];
  const float d = std::sqrt(static_cast<float>(std::abs(v)));
  return v < 0 ? -d : d;
}

std::vector<float> LocalBlock::sdfValues() const {
  std::vector<float> out(sdf_sq.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = sdf(i);
  return out;
}

std::vector<std::int8_t> targetSignedSquaredDistance(const std::vector<std::uint8_t>& state, int size,
                                                      int truncation) {
  const std::size_t n = static_cast<std::size_t>(size) * size * size;
  VOX_CHECK_EQ(state.size(), n);
  const std::uint32_t t2 = static_cast<std::uint32_t>(truncation * truncation);
  std::vector<std::uint8_t> target(n), other(n);
  for (std::size_t i = 0; i < n; ++i) {
    target[i] = state[i] == kBlockTarget;
    other[i] = !target[i];
  }
  // Outside: distance to the nearest target voxel; inside: to the nearest non-target.
  const auto to_target = squaredDistanceTransform(target, size, size, size);
  const auto to_other = squaredDistanceTransform(other, size, size, size);
  std::vector<std::int8_t> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (target[i])
      out[i] = static_cast<std::int8_t>(-static_cast<int>(std::min(to_other[i], t2)));
    else
      out[i] = static_cast<std::int8_t>(std::min(to_target[i], t2));
  }
  return out;
}

LocalBlock extractLocalBlock(const InstanceGrid& grid, const Box& box, int object_index,
                             const LocalBlockOptions& opt) {
  if (opt.size < 2 || opt.size > 256)
    throw ConfigError("local block: size K = " + std::to_string(opt.size) + " is outside [2, 256]");
  if (opt.sdf_truncation < 1 || opt.sdf_truncation > 11)
    throw ConfigError("local block: sdf_truncation = " + std::to_string(opt.sdf_truncation) +
                      " is outside [1, 11] voxels (its square is stored as int8)");
  if (object_index < 0) throw FormatError("local block: object index " + std::to_string(object_index) + " < 0");

  const int k = opt.size;
  const float s = grid.lattice().voxel_size;
  const auto it = std::find(grid.class_names.begin(), grid.class_names.end(), "structure");
  const std::int16_t outside_cls =
      it == grid.class_names.end() ? InstanceGrid::kNoClass
                                   : static_cast<std::int16_t>(it - grid.class_names.begin());

  LocalBlock b;
  b.size = k;
  b.target_instance = object_index + 1;
  const std::size_t n = static_cast<std::size_t>(k) * k * k;
  b.state.resize(n);
  b.cls.resize(n);
  b.instance.resize(n);
  const glm::vec3 base = glm::vec3(opt.shift) - 0.5f * static_cast<float>(k) + 0.5f;
  for (int c = 0; c < k; ++c)
    for (int bb = 0; bb < k; ++bb)
      for (int a = 0; a < k; ++a) {
        const glm::vec3 local = (base + glm::vec3(a, bb, c)) * s;
        const glm::ivec3 ijk = grid.lattice().indexOf(box.toWorld(local));
        std::int32_t id;
        std::int16_t cl;
        if (grid.contains(ijk)) {
          id = grid.id(ijk);
          cl = id == InstanceGrid::kFree ? InstanceGrid::kNoClass : grid.cls(ijk);
        } else {
          id = InstanceGrid::kStructure;
          cl = outside_cls;
        }
        const std::size_t i = b.offset(a, bb, c);
        b.instance[i] = id;
        b.cls[i] = cl;
        b.state[i] = id == InstanceGrid::kFree ? kBlockFree : id == b.target_instance ? kBlockTarget : kBlockContext;
      }
  b.sdf_sq = targetSignedSquaredDistance(b.state, k, opt.sdf_truncation);
  return b;
}

}  // namespace voxscene
