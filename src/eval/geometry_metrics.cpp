#include "voxscene/eval/geometry_metrics.h"

#include <algorithm>

namespace voxscene {

CollisionMetrics collisionMetrics(const std::vector<OccupancyGrid>& solids, double epsilon) {
  CollisionMetrics m;
  std::vector<std::size_t> sizes(solids.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < solids.size(); ++i) total += sizes[i] = voxelCount(solids[i]);
  double severity = 0, shared = 0;
  for (std::size_t i = 0; i < solids.size(); ++i)
    for (std::size_t j = i + 1; j < solids.size(); ++j) {
      ++m.pairs;
      const std::size_t inter = intersectionCount(solids[i], solids[j]);
      if (!inter) continue;
      ++m.colliding_pairs;
      shared += static_cast<double>(inter);
      severity += std::max(static_cast<double>(inter) / static_cast<double>(sizes[i]),
                           static_cast<double>(inter) / static_cast<double>(sizes[j]));
    }
  m.I_p = m.pairs ? severity / static_cast<double>(m.pairs) : 0.0;
  m.OR = shared / (static_cast<double>(total) - shared + epsilon);
  return m;
}

FloorMetrics floorMetrics(const std::vector<OccupancyGrid>& solids, const Lattice& lattice, const Polygon2& floor,
                          float eta) {
  FloorMetrics m;
  for (const auto& g : solids) {
    std::size_t out = 0;
    // Columns share their xz projection: test each column once.
    for (int z = 0; z < g.dims.z; ++z)
      for (int x = 0; x < g.dims.x; ++x) {
        std::size_t in_column = 0;
        for (int y = 0; y < g.dims.y; ++y) in_column += g.data[g.offset(x, y, z)];
        if (!in_column) continue;
        const glm::vec3 c = lattice.centre(g.lo + glm::ivec3(x, 0, z));
        const glm::vec2 q(c.x, c.z);
        const bool inside = pointInPolygon(floor, q) || distanceToPolygonBoundary(floor, q) <= eta;
        if (!inside) out += in_column;
        m.voxels += in_column;
      }
    m.voxels_out += out;
    m.objects_out += out ? 1 : 0;
  }
  m.R_o = solids.empty() ? 0.0 : static_cast<double>(m.objects_out) / static_cast<double>(solids.size());
  m.R_vo = m.voxels ? static_cast<double>(m.voxels_out) / static_cast<double>(m.voxels) : 0.0;
  return m;
}

}  // namespace voxscene
