// Axis-aligned bounding box in 3D; empty until a point is added.
#pragma once

#include <glm/glm.hpp>
#include <limits>

namespace voxscene {

struct Aabb {
  glm::vec3 lo{std::numeric_limits<float>::max()};
  glm::vec3 hi{-std::numeric_limits<float>::max()};

  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void add(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(const Aabb& b) {
    if (b.empty()) return;
    add(b.lo);
    add(b.hi);
  }
  glm::vec3 centre() const { return 0.5f * (lo + hi); }
  glm::vec3 extent() const { return empty() ? glm::vec3(0.f) : hi - lo; }
  float volume() const {
    glm::vec3 e = extent();
    return e.x * e.y * e.z;
  }
};

}  // namespace voxscene
