#include "voxscene/geometry/box.h"

#include <cmath>

namespace voxscene {

glm::mat3 yawMatrix(float a) {
  const float c = std::cos(a), s = std::sin(a);
  // glm is column-major: columns are the images of the x, y, z axes.
  return glm::mat3(glm::vec3(c, 0.f, -s), glm::vec3(0.f, 1.f, 0.f), glm::vec3(s, 0.f, c));
}

float wrapAngle(float a) {
  const double two_pi = 2.0 * M_PI;
  double w = std::fmod(static_cast<double>(a) + M_PI, two_pi);
  if (w < 0) w += two_pi;
  float r = static_cast<float>(w - M_PI);
  if (r >= static_cast<float>(M_PI)) r = -static_cast<float>(M_PI);
  return r;
}

float yawFromMatrix(const glm::mat3& r) {
  // Image of +X is (cos, 0, -sin).
  return wrapAngle(std::atan2(-r[0].z, r[0].x));
}

glm::vec3 Box::toWorld(const glm::vec3& p) const { return yawMatrix(angle) * p + position; }

glm::vec3 Box::toLocal(const glm::vec3& p) const {
  return glm::transpose(yawMatrix(angle)) * (p - position);
}

bool Box::contains(const glm::vec3& p, float margin) const {
  const glm::vec3 l = glm::abs(toLocal(p));
  return l.x <= size.x + margin && l.y <= size.y + margin && l.z <= size.z + margin;
}

std::array<glm::vec3, 8> Box::corners() const {
  std::array<glm::vec3, 8> out;
  for (int i = 0; i < 8; ++i) {
    glm::vec3 s((i & 1) ? 1.f : -1.f, (i & 2) ? 1.f : -1.f, (i & 4) ? 1.f : -1.f);
    out[i] = toWorld(s * size);
  }
  return out;
}

}  // namespace voxscene
