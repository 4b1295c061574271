#include "voxscene/geometry/squaring.h"

#include <algorithm>
#include <cmath>

#include "voxscene/geometry/box.h"

namespace voxscene {

std::vector<float> squaringTurns(float angle, const Polygon2& edges, float max_turn) {
  std::vector<float> turns;
  if (!(max_turn > 0)) return turns;
  const glm::vec3 axis = yawMatrix(angle) * glm::vec3(1.f, 0.f, 0.f);
  const float phi = std::atan2(axis.z, axis.x);  // the +X axis's direction in (x, z)
  const float quarter = static_cast<float>(M_PI / 2);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const glm::vec2 e = edges[(k + 1) % edges.size()] - edges[k];
    if (glm::dot(e, e) < 1e-8f) continue;
    float d = std::atan2(e.y, e.x) - phi;
    d = d - quarter * std::round(d / quarter);  // to the nearest square angle, within ±45°
    if (std::abs(d) < 1e-4f) return {};         // square with this edge already
    if (std::abs(d) > max_turn) continue;
    const float turn = -d;  // yawMatrix(a) takes +X to the direction of angle -a in (x, z)
    if (std::none_of(turns.begin(), turns.end(), [&](float u) { return std::abs(u - turn) < 1e-4f; }))
      turns.push_back(turn);
  }
  std::sort(turns.begin(), turns.end(), [](float a, float b) { return std::abs(a) < std::abs(b); });
  return turns;
}

}  // namespace voxscene
