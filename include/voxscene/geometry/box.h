// Oriented box in the ATISS/DiffuScene convention (docs/formats.md §1): centre, half extents
// in the object's canonical axes (width X, height Y, depth Z, front +Z), yaw about +Y.
// Anchors, ground-truth boxes and generated boxes are all Boxes in the room frame.
#pragma once

#include <array>
#include <string>

#include <glm/glm.hpp>

namespace voxscene {

struct Box {
  glm::vec3 position{0.f};  // centre, metres
  glm::vec3 size{0.f};      // half extents, metres
  float angle = 0.f;        // yaw, radians, wrapped to [-pi, pi)
  std::string category;

  // Canonical (object) frame -> room frame for a point: R(angle) * p + position.
  glm::vec3 toWorld(const glm::vec3& p_local) const;
  glm::vec3 toLocal(const glm::vec3& p_world) const;
  bool contains(const glm::vec3& p_world, float margin = 0.f) const;
  std::array<glm::vec3, 8> corners() const;
  float volume() const { return 8.f * size.x * size.y * size.z; }
};

// Yaw rotation of docs/formats.md §1: x' = cos·x + sin·z, z' = −sin·x + cos·z.
glm::mat3 yawMatrix(float angle);
// Wraps to [-pi, pi).
float wrapAngle(float angle);
// Yaw of a rotation matrix's +Z... i.e. the angle whose yawMatrix best matches `r` about +Y.
float yawFromMatrix(const glm::mat3& r);

}  // namespace voxscene
