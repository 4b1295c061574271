// A Box from its class, centre, half extents and yaw: the tests' shorthand.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "voxscene/geometry/box.h"

namespace testbox {

inline voxscene::Box box(const std::string& category, glm::vec3 position, glm::vec3 half, float angle = 0.f) {
  voxscene::Box b;
  b.category = category;
  b.position = position;
  b.size = half;
  b.angle = angle;
  return b;
}

}  // namespace testbox
