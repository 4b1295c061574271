#include "voxscene/eval/surface_chamfer.h"

#include <algorithm>
#include <cmath>


#include "voxscene/geometry/point_kdtree.h"
#include "voxscene/util/random.h"

namespace voxscene {
namespace {

// Mean distance from every point of `query` to its nearest point of `data`.
double meanNearest(const std::vector<glm::vec3>& data, const std::vector<glm::vec3>& query) {
  double sum = 0;
  for (float d2 : PointKdTree(data).nearestSquared(query)) sum += std::sqrt(static_cast<double>(std::max(d2, 0.0f)));
  return sum / static_cast<double>(query.size());
}

}  // namespace

std::vector<glm::vec3> sampleSurface(const Mesh& mesh, std::size_t n, std::uint64_t seed) {
  std::vector<double> cumulative;  // running area over the triangles
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a(mesh.vertices[t.x]), b(mesh.vertices[t.y]), c(mesh.vertices[t.z]);
    const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
    total += std::isfinite(area) ? area : 0.0;
    cumulative.push_back(total);
  }
  std::vector<glm::vec3> out;
  if (!n || !(total > 0)) return out;
  out.reserve(n);
  Rng rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    const double pick = unitUniform(rng) * total;
    const auto k = static_cast<std::size_t>(
        std::min<std::ptrdiff_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
                                 static_cast<std::ptrdiff_t>(cumulative.size()) - 1));
    const auto& t = mesh.triangles[k];
    // Uniform on the triangle: fold the unit square's upper half onto the lower.
    double u = unitUniform(rng), v = unitUniform(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const glm::dvec3 a(mesh.vertices[t.x]), b(mesh.vertices[t.y]), c(mesh.vertices[t.z]);
    out.emplace_back(a + u * (b - a) + v * (c - a));
  }
  return out;
}

std::optional<double> chamferDistance(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  if (a.empty() || b.empty()) return std::nullopt;
  return 0.5 * (meanNearest(b, a) + meanNearest(a, b));
}

std::optional<double> surfaceChamfer(const Mesh& a, const Mesh& b, std::size_t points) {
  return chamferDistance(sampleSurface(a, points, 0x5A3C1u), sampleSurface(b, points, 0x5A3C2u));
}

}  // namespace voxscene
