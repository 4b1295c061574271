#include "voxscene/geometry/mesh.h"

#include <algorithm>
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

namespace {

// The heights at which the vertical line through (x, z) = `xz` meets `supports`, sorted.
std::vector<double> verticalCrossings(const std::vector<const Mesh*>& supports, const glm::vec2& xz) {
  constexpr double kEps = 1e-9;
  std::vector<double> ys;
  const double px = xz.x, pz = xz.y;
  for (const Mesh* m : supports)
    for (const auto& t : m->triangles) {
      const glm::dvec3 a(m->vertices[t.x]), b(m->vertices[t.y]), c(m->vertices[t.z]);
      if (px < std::min({a.x, b.x, c.x}) - kEps || px > std::max({a.x, b.x, c.x}) + kEps ||
          pz < std::min({a.z, b.z, c.z}) - kEps || pz > std::max({a.z, b.z, c.z}) + kEps)
        continue;
      // Barycentric coordinates of (px, pz) in the x–z projection.
      const double ux = b.x - a.x, uz = b.z - a.z, vx = c.x - a.x, vz = c.z - a.z;
      const double den = ux * vz - uz * vx;
      if (std::abs(den) < 1e-14) continue;  // seen edge-on from above
      const double wx = px - a.x, wz = pz - a.z;
      const double s = (wx * vz - wz * vx) / den, r = (ux * wz - uz * wx) / den;
      if (s < -kEps || r < -kEps || s + r > 1.0 + kEps) continue;
      ys.push_back(a.y + s * (b.y - a.y) + r * (c.y - a.y));
    }
  std::sort(ys.begin(), ys.end());
  // A point on a shared edge is met by both triangles: one crossing.
  ys.erase(std::unique(ys.begin(), ys.end(), [](double p, double q) { return q - p < 1e-6; }), ys.end());
  return ys;
}

// The first of the sorted crossings `ys` above height `y` (a crossing at `y` is below it).
std::vector<double>::const_iterator firstAbove(const std::vector<double>& ys, float y) {
  return std::upper_bound(ys.begin(), ys.end(), static_cast<double>(y) + 1e-7);
}

}  // namespace

std::optional<float> supportHeight(const std::vector<const Mesh*>& supports, const glm::vec2& xz, float from_y) {
  const std::vector<double> ys = verticalCrossings(supports, xz);
  const auto above = firstAbove(ys, from_y);
  if (above == ys.begin()) return std::nullopt;
  return static_cast<float>(*std::prev(above));
}

bool standOnSupport(Box& box, const std::vector<const Mesh*>& supports) {
  if (supports.empty()) return false;
  const std::vector<double> ys = verticalCrossings(supports, {box.position.x, box.position.z});
  const auto above = firstAbove(ys, box.position.y);
  // A centre inside a board (an odd number of its surfaces above it) rises onto the
  // board's top, where that is within the box's height: the highest surface below it
  // would be the board's underside, and the item would be left inside the board.
  const bool inside = (ys.end() - above) % 2 == 1;
  if (inside && *above <= static_cast<double>(box.position.y + box.size.y)) {
    box.position.y = static_cast<float>(*above) + box.size.y;
    return true;
  }
  if (above == ys.begin()) return false;
  box.position.y = static_cast<float>(*std::prev(above)) + box.size.y;
  return true;
}

}  // namespace voxscene
