#include "voxscene/geometry/mesh.h"

#include <cmath>

namespace voxscene {
namespace {
bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

Aabb Mesh::bounds() const {
  Aabb b;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) b.add(vertices[t[k]]);
  return b;
}

void Mesh::transform(const glm::mat4& m) {
  for (auto& v : vertices) v = glm::vec3(m * glm::vec4(v, 1.f));
}

void Mesh::append(const Mesh& other) {
  const int vbase = static_cast<int>(vertices.size());
  const int mbase = static_cast<int>(materials.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  materials.insert(materials.end(), other.materials.begin(), other.materials.end());
  for (std::size_t i = 0; i < other.triangles.size(); ++i) {
    triangles.push_back(other.triangles[i] + glm::ivec3(vbase));
    const int mat = i < other.triangle_material.size() ? other.triangle_material[i] : -1;
    triangle_material.push_back(mat < 0 ? -1 : mat + mbase);
  }
}

std::size_t Mesh::removeDegenerate(float min_area) {
  triangle_material.resize(triangles.size(), -1);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const glm::ivec3 t = triangles[i];
    const glm::vec3 a = vertices[t.x], b = vertices[t.y], c = vertices[t.z];
    if (!finite3(a) || !finite3(b) || !finite3(c)) continue;
    const float area = 0.5f * glm::length(glm::cross(b - a, c - a));
    if (!(area > min_area)) continue;
    triangles[kept] = t;
    triangle_material[kept] = triangle_material[i];
    ++kept;
  }
  const std::size_t dropped = triangles.size() - kept;
  triangles.resize(kept);
  triangle_material.resize(kept);
  return dropped;
}

double Mesh::surfaceArea() const {
  double s = 0;
  for (const auto& t : triangles)
    s += 0.5 * glm::length(glm::cross(vertices[t.y] - vertices[t.x], vertices[t.z] - vertices[t.x]));
  return s;
}

}  // namespace voxscene
