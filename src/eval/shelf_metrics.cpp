#include "voxscene/eval/shelf_metrics.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/eval/geometry_metrics.h"
#include "voxscene/io/obj_io.h"

namespace voxscene {
namespace {

using V3 = glm::dvec3;

// Which voxels of Ω_S^{+η} a shelf-frame point violates.
struct ShelfBounds {
  glm::vec3 lo, hi;  // Ω_S in the shelf frame
  float open = 0, other = 0;

  bool inside(const glm::vec3& p) const {
    return p.x >= lo.x - other && p.x <= hi.x + other && p.y >= lo.y - other && p.y <= hi.y + other &&
           p.z >= lo.z - other && p.z <= hi.z + open;
  }
  // Outside only through the opening, its projection inside the aperture.
  bool benign(const glm::vec3& p) const {
    return p.z > hi.z + open && p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
  }
};

bool overlapsOnAxis(const V3& axis, const V3& v0, const V3& v1, const V3& v2, const V3& h) {
  const double p0 = glm::dot(axis, v0), p1 = glm::dot(axis, v1), p2 = glm::dot(axis, v2);
  const double r = h.x * std::abs(axis.x) + h.y * std::abs(axis.y) + h.z * std::abs(axis.z);
  return !(std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r);
}

Mesh transformed(const Mesh& m, const glm::mat4& t) {
  Mesh out;
  out.vertices.reserve(m.vertices.size());
  for (const auto& v : m.vertices) out.vertices.emplace_back(t * glm::vec4(v, 1.f));
  out.triangles = m.triangles;
  return out;
}

bool boxesOverlap(const Aabb& a, const Aabb& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z &&
         b.lo.z <= a.hi.z;
}

}  // namespace

glm::mat4 shelfFrameMatrix(const Box& volume) {
  const glm::mat4 unyaw(glm::transpose(yawMatrix(volume.angle)));
  return unyaw * glm::translate(glm::mat4(1.f), glm::vec3(-volume.position.x, 0.f, -volume.position.z));
}

ShelfGeometry shelfGeometryFromResult(const ResultScene& scene, const std::filesystem::path& objects_json) {
  const std::string where = objects_json.string();
  if (scene.structure.empty())
    throw FormatError(where + ": structure: empty; a shelf scene needs its shelf (largeshelf) as structure");
  ShelfGeometry g;
  const auto shelf = std::find_if(scene.structure.begin(), scene.structure.end(),
                                  [](const ResultStructure& s) { return s.box.category == "largeshelf"; });
  g.volume = (shelf != scene.structure.end() ? *shelf : scene.structure.front()).box;
  if (scene.structure.size() > 1)
    spdlog::warn("{}: {} structures; the shelf volume is the box of the {} one", where, scene.structure.size(),
                 shelf != scene.structure.end() ? "largeshelf" : "first");
  for (std::size_t i = 0; i < scene.structure.size(); ++i) {
    const ResultStructure& s = scene.structure[i];
    if (s.mesh.empty())
      throw FormatError(where + ": structure[" + std::to_string(i) +
                        "].mesh: empty; the shelf metrics need the shelf's triangles");
    Mesh m = readObj(resolveResultPath(objects_json, s.mesh));
    m.transform(boxFitMatrix(m.bounds(), s.box));
    g.mesh.append(m);
  }
  return g;
}

bool triangleOverlapsAabb(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const Aabb& box) {
  const V3 centre = 0.5 * (V3(box.lo) + V3(box.hi));
  const V3 h = glm::max(0.5 * (V3(box.hi) - V3(box.lo)), V3(0.0));
  const V3 v0 = V3(a) - centre, v1 = V3(b) - centre, v2 = V3(c) - centre;
  // The box's face normals.
  for (int k = 0; k < 3; ++k) {
    V3 axis(0.0);
    axis[k] = 1.0;
    if (!overlapsOnAxis(axis, v0, v1, v2, h)) return false;
  }
  // The triangle's normal (zero for a degenerate triangle: never separating).
  const V3 e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  if (!overlapsOnAxis(glm::cross(e0, e1), v0, v1, v2, h)) return false;
  // Edge × box-axis directions.
  for (const V3& e : {e0, e1, e2})
    for (int k = 0; k < 3; ++k) {
      V3 u(0.0);
      u[k] = 1.0;
      if (!overlapsOnAxis(glm::cross(u, e), v0, v1, v2, h)) return false;
    }
  return true;
}

Aabb shrunkAabb(const Aabb& box, float margin) {
  Aabb out = box;
  for (int k = 0; k < 3; ++k) {
    if (box.hi[k] - box.lo[k] >= 2.f * margin) {
      out.lo[k] = box.lo[k] + margin;
      out.hi[k] = box.hi[k] - margin;
    } else {
      out.lo[k] = out.hi[k] = 0.5f * (box.lo[k] + box.hi[k]);
    }
  }
  return out;
}

ShelfMetrics shelfMetrics(const ShelfGeometry& shelf, const std::vector<Mesh>& meshes,
                          const std::vector<OccupancyGrid>& solids, const Lattice& lattice,
                          const ShelfMetricOptions& opt) {
  VOX_CHECK_EQ(meshes.size(), solids.size());
  const glm::mat4 to_shelf = shelfFrameMatrix(shelf.volume);
  const Box& v = shelf.volume;
  const ShelfBounds bounds{{-v.size.x, v.position.y - v.size.y, -v.size.z},
                           {v.size.x, v.position.y + v.size.y, v.size.z},
                           opt.open_face_margin,
                           opt.other_face_margin};
  const Mesh shelf_local = transformed(shelf.mesh, to_shelf);
  std::vector<Aabb> shelf_tri_bounds;
  shelf_tri_bounds.reserve(shelf_local.triangles.size());
  for (const auto& t : shelf_local.triangles) {
    Aabb b;
    b.add(shelf_local.vertices[t.x]);
    b.add(shelf_local.vertices[t.y]);
    b.add(shelf_local.vertices[t.z]);
    shelf_tri_bounds.push_back(b);
  }
  std::vector<Mesh> local;
  local.reserve(meshes.size());
  for (const auto& m : meshes) local.push_back(transformed(m, to_shelf));

  ShelfMetrics r;
  r.objects = meshes.size();
  r.verdicts.resize(meshes.size());
  std::size_t n_out = 0, n_collide = 0, n_float = 0;
  std::vector<OccupancyGrid> contained;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    ShelfObjectVerdict& o = r.verdicts[i];
    // R_o: every solid voxel centre against Ω_S^{+η}.
    const OccupancyGrid& g = solids[i];
    bool harmful = false, benign = false;
    for (int z = 0; z < g.dims.z; ++z)
      for (int y = 0; y < g.dims.y; ++y)
        for (int x = 0; x < g.dims.x; ++x) {
          if (!g.data[g.offset(x, y, z)]) continue;
          const glm::vec3 p(to_shelf * glm::vec4(lattice.centre(g.lo + glm::ivec3(x, y, z)), 1.f));
          if (bounds.inside(p)) continue;
          ++o.voxels_out;
          (bounds.benign(p) ? benign : harmful) = true;
        }
    o.out = harmful;
    o.spill = benign && !harmful;
    // R_s: the shrunk AABB against every shelf triangle.
    const Aabb box = local[i].bounds();
    if (!box.empty()) {
      const Aabb shrunk = shrunkAabb(box, opt.intrusion_margin);
      for (std::size_t t = 0; t < shelf_local.triangles.size() && !o.collides; ++t) {
        if (!boxesOverlap(shelf_tri_bounds[t], shrunk)) continue;
        const glm::ivec3 tri = shelf_local.triangles[t];
        o.collides = triangleOverlapsAabb(shelf_local.vertices[tri.x], shelf_local.vertices[tri.y],
                                          shelf_local.vertices[tri.z], shrunk);
      }
      // R_f: the support under the AABB's centre (the shelf and the other objects).
      std::vector<const Mesh*> supports{&shelf_local};
      for (std::size_t j = 0; j < local.size(); ++j)
        if (j != i) supports.push_back(&local[j]);
      const glm::vec3 c = box.centre();
      o.bottom = box.lo.y;
      o.support = supportHeight(supports, {c.x, c.z}, c.y);
      o.floating = !o.support || o.bottom - *o.support > opt.float_tolerance;
    } else {
      o.floating = true;  // an object without vertices stands on nothing
    }
    n_out += o.out;
    n_collide += o.collides;
    n_float += o.floating;
    if (!o.out) contained.push_back(solids[i]);
  }
  if (r.objects) {
    const double n = static_cast<double>(r.objects);
    r.R_o = static_cast<double>(n_out) / n;
    r.R_s = static_cast<double>(n_collide) / n;
    r.R_f = static_cast<double>(n_float) / n;
  }
  r.contained = contained.size();
  const CollisionMetrics c = collisionMetrics(contained);
  r.I_p = c.I_p;
  r.OR = c.OR;
  return r;
}

}  // namespace voxscene
