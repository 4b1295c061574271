#include "voxscene/retrieve/settle.h"

#include "retrieve/settle_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/squaring.h"
#include "voxscene/voxel/solid_voxels.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

glm::mat4 SettleMove::matrix(const Box& box) const {
  // x' = p + t + T R S R^T (x - p), with p the pivot (the bottom centre: y shrinks about
  // the bottom, x and z about the centre) and T the turn about the vertical through it.
  const glm::mat3 r = yawMatrix(box.angle);
  const glm::vec3 o(0.f, -box.size.y, 0.f);
  const glm::mat3 a = yawMatrix(yaw) * r *
                      glm::mat3(glm::vec3(scale.x, 0, 0), glm::vec3(0, scale.y, 0), glm::vec3(0, 0, scale.z)) *
                      glm::transpose(r);
  const glm::vec3 pivot = box.position + r * o;
  glm::mat4 m(a);
  m[3] = glm::vec4(pivot + translation - a * pivot, 1.f);
  return m;
}

Box SettleMove::applied(const Box& box) const {
  Box b = box;
  const float bottom = b.position.y - b.size.y;
  b.size *= scale;
  b.position += translation;
  b.position.y = bottom + translation.y + b.size.y;
  b.angle = wrapAngle(b.angle + yaw);  // the turn is about the vertical through the centre
  return b;
}

SettleOptions anchorShiftOptions(const SettleOptions& settle, float reach) {
  SettleOptions o = settle;
  o.max_move = reach;
  o.shrink_height = false;  // it moves in x/z: a size error there is what it forgives
  o.rounds = 2 * static_cast<int>(std::ceil(reach / settle.pitch)) + 4;  // a step a round, out and back
  return o;
}

SettleOptions lastResortOptions(const SettleOptions& settle, float max_shrink) {
  SettleOptions o = settle;
  o.max_move = 0.f;
  o.max_turn_deg = 0.f;
  o.shrink_height = false;  // what collides there, side by side, meets in x/z
  o.max_shrink = max_shrink;
  o.shrink_levels = std::max(2, static_cast<int>(std::ceil(max_shrink / std::max(1e-3f, settle.max_shrink) - 1e-4f)));
  o.gradual_shrink = true;
  // A collision voxel freed is worth 50 solid voxels given up: a table is not cut by a
  // third for a chair's leg under it, a jar half inside another is. Chosen on the
  // validation split among 0, 0.02, 0.05 and 0.1 (docs/results.md).
  o.shrink_cost = 0.02f;
  o.rounds = 2 * o.shrink_levels + 2;  // a level a round at most: the deepest shrink twice over, and spare
  return o;
}

SettleOptions lastResortMoveOptions(const SettleOptions& settle, float reach, std::size_t objects) {
  SettleOptions o = settle;
  o.max_move = reach;
  o.max_shrink = 0.f;
  o.max_turn_deg = 0.f;
  o.jumps = true;
  o.rounds = 2 * static_cast<int>(objects);
  return o;
}

SettleOptions separationOptions(const SettleOptions& settle, float reach, std::size_t objects) {
  SettleOptions o = lastResortMoveOptions(settle, reach, objects);
  o.free_only = true;
  return o;
}

float separationReach(const CollisionDepth& depth, float pitch) {
  return std::min(2.f * depth.clear, 4.f * depth.deepest) + pitch;
}

float remainingShrink(const glm::vec3& scale, float max_shrink) {
  const float smallest = std::min({scale.x, scale.y, scale.z});
  return smallest > 0 ? std::max(0.f, 1.f - (1.f - max_shrink) / smallest) : 0.f;
}

std::vector<CollisionDepth> collisionDepths(const std::vector<SettleObject>& objects, const Polygon2& floor,
                                            const std::vector<Mesh>& structure, float pitch, float floor_margin) {
  const Lattice lattice{pitch, glm::vec3(0.f)};
  const std::size_t n = objects.size();
  struct Point {
    glm::ivec3 v;
    bool interior;  // all six neighbours solid: what meets the structure's interior
  };
  std::vector<OccupancyGrid> solids(n);
  std::vector<std::vector<Point>> points(n);
  glm::ivec3 lo(std::numeric_limits<int>::max()), hi(std::numeric_limits<int>::min());  // (x, z) of all solids
  int widest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    solids[i] = solidVoxels(objects[i].mesh, lattice);
    const OccupancyGrid& g = solids[i];
    const OccupancyGrid core = erodeOnce(g);
    for (int z = 0; z < g.dims.z; ++z)
      for (int y = 0; y < g.dims.y; ++y)
        for (int x = 0; x < g.dims.x; ++x)
          if (g.data[g.offset(x, y, z)])
            points[i].push_back({g.lo + glm::ivec3(x, y, z), core.data[g.offset(x, y, z)] != 0});
    if (points[i].empty()) continue;
    lo = glm::min(lo, g.lo);
    hi = glm::max(hi, g.lo + g.dims);
    widest = std::max({widest, g.dims.x, g.dims.z});
  }
  std::vector<CollisionDepth> depth(n);
  if (lo.x > hi.x) return depth;
  // The structure's interior (its shell's, as the settle's free places see it): an
  // object's interior there is sunk into a panel past contact.
  std::vector<OccupancyGrid> panels;
  for (const Mesh& m : structure) panels.push_back(erodeOnce(shellVoxels(m, lattice)));
  auto in_panel = [&](const glm::ivec3& c) {
    return std::any_of(panels.begin(), panels.end(), [&](const OccupancyGrid& g) { return g.get(c) != 0; });
  };
  // Columns outside the floor dilated by the margin, over every solid's reach (two
  // solids' extents: past those no pair shares a voxel); beyond it all is outside.
  const int pad = 2 * widest + 2;
  const glm::ivec2 mlo(lo.x - pad, lo.z - pad), mdims(hi.x - lo.x + 2 * pad, hi.z - lo.z + 2 * pad);
  const std::vector<std::uint8_t> outside_mask = outsideColumns(floor, mlo, mdims, pitch, floor_margin);
  auto outside = [&](const glm::ivec3& c) {
    if (outside_mask.empty()) return false;
    const int i = c.x - mlo.x, k = c.z - mlo.y;
    return i < 0 || k < 0 || i >= mdims.x || k >= mdims.y || outside_mask[static_cast<std::size_t>(k) * mdims.x + i];
  };
  const std::array<glm::ivec3, 4> dirs = {glm::ivec3(1, 0, 0), glm::ivec3(-1, 0, 0), glm::ivec3(0, 0, 1),
                                          glm::ivec3(0, 0, -1)};
  // The fewest steps along one of `dirs` after which `hit(point, voxel)` holds for none
  // of `pts`, trying at most `most` steps; `most` where none frees it within them.
  auto steps = [&](const std::vector<Point>& pts, int most, const auto& hit) {
    int best = most;
    for (const glm::ivec3& d : dirs)
      for (int k = 1; k < best; ++k)
        if (std::none_of(pts.begin(), pts.end(), [&](const Point& p) { return hit(p, p.v + k * d); })) {
          best = k;
          break;
        }
    return best;
  };
  auto in_structure = [&](const Point& p, const glm::ivec3& c) { return p.interior && in_panel(c); };
  for (std::size_t i = 0; i < n; ++i) {
    if (points[i].empty()) continue;
    std::vector<std::size_t> partners;
    int deepest = 0, most = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || points[j].empty()) continue;
      auto in_j = [&](const Point&, const glm::ivec3& c) { return solids[j].get(c) != 0; };
      if (std::none_of(points[i].begin(), points[i].end(), [&](const Point& p) { return in_j(p, p.v); })) continue;
      partners.push_back(j);
      // Past the two solids' extents along the axis, none is left shared.
      const glm::ivec3 span = solids[i].dims + solids[j].dims;
      most = std::max(most, std::max(span.x, span.z) + 1);
      deepest = std::max(deepest, steps(points[i], most, in_j));
    }
    auto out_at = [&](const Point&, const glm::ivec3& c) { return outside(c); };
    const bool out = std::any_of(points[i].begin(), points[i].end(), [&](const Point& p) { return outside(p.v); });
    if (out) {
      most = std::max(most, pad);
      deepest = std::max(deepest, steps(points[i], pad, out_at));
    }
    const bool sunk =
        std::any_of(points[i].begin(), points[i].end(), [&](const Point& p) { return in_structure(p, p.v); });
    if (sunk) {  // past its own extent, a panel thinner than it is left behind
      most = std::max(most, 2 * std::max(solids[i].dims.x, solids[i].dims.z) + 1);
      deepest = std::max(deepest, steps(points[i], most, in_structure));
    }
    if (partners.empty() && !out && !sunk) continue;
    depth[i].deepest = static_cast<float>(deepest) * pitch;
    const int clear = steps(points[i], most, [&](const Point& p, const glm::ivec3& c) {
      return outside(c) || (sunk && in_structure(p, c)) ||
             std::any_of(partners.begin(), partners.end(), [&](std::size_t j) { return solids[j].get(c) != 0; });
    });
    depth[i].clear = static_cast<float>(clear) * pitch;
  }
  return depth;
}

std::vector<SettleMove> settleObjects(const std::vector<SettleObject>& objects, const Polygon2& floor,
                                      const std::vector<Mesh>& structure, const SettleOptions& opt) {
  // The passes, in order, and what each leaves for the next: retrieve/settle_search.h.
  SettleSearch search(objects, floor, structure, opt);
  return search.run();
}

}  // namespace voxscene
