#include "voxscene/retrieve/settle.h"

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

namespace {

// 1 for each (x, z) lattice column from `lo` (dims.x × dims.y of them, x fastest) whose
// centre lies outside `floor` dilated by `margin`; empty for no floor.
std::vector<std::uint8_t> outsideColumns(const Polygon2& floor, const glm::ivec2& lo, const glm::ivec2& dims,
                                         float pitch, float margin) {
  std::vector<std::uint8_t> out;
  if (floor.empty()) return out;
  out.resize(static_cast<std::size_t>(dims.x) * dims.y);
  for (int k = 0; k < dims.y; ++k)
    for (int i = 0; i < dims.x; ++i) {
      const glm::vec2 q((lo.x + i + 0.5f) * pitch, (lo.y + k + 0.5f) * pitch);
      out[static_cast<std::size_t>(k) * dims.x + i] =
          !(pointInPolygon(floor, q) || distanceToPolygonBoundary(floor, q) <= margin);
    }
  return out;
}

struct SolidVoxel {
  glm::ivec3 v;
  glm::vec3 local{0.f};  // its centre in the box's frame about the pivot (Mapper::local)
  bool core = true;      // meets other objects (with contact_ok: only where all six neighbours are solid)
  bool inner = true;     // meets the structure (with structure_contact_ok: likewise)
};

struct Move {
  glm::ivec2 step{0};  // translation in lattice steps (x, z)
  glm::vec3 scale{1.f};
  glm::ivec3 level{0};  // the shrink's level per axis (0: none)
  float yaw = 0;                // turn, radians
  glm::mat3 turn{1.f};          // yawMatrix(yaw)
  float size = 0;  // how big the move is: smaller moves win ties
  bool still() const { return scale == glm::vec3(1.f) && yaw == 0.f; }
};

// Where the solid voxel `p` of an object lands under a move, as a lattice index.
struct Mapper {
  float pitch;
  glm::mat3 r, rt;
  glm::vec3 pivot;  // room frame
  // The centre of voxel `v` in the box's frame about the pivot: worked out once a voxel,
  // as every shrink and turn of the search maps it again.
  glm::vec3 local(const glm::ivec3& v) const { return rt * ((glm::vec3(v) + 0.5f) * pitch - pivot); }
  glm::ivec3 operator()(const SolidVoxel& p, const Move& m) const {
    if (m.still()) return p.v + glm::ivec3(m.step.x, 0, m.step.y);
    glm::vec3 a = r * (p.local * m.scale);
    if (m.yaw != 0.f) a = m.turn * a;  // yawMatrix(0) is the identity: the same, exactly
    const glm::vec3 q = pivot + a + glm::vec3(m.step.x * pitch, 0.f, m.step.y * pitch);
    return glm::ivec3(glm::floor(q / pitch));
  }
};

}  // namespace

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

float remainingShrink(const glm::vec3& scale, float max_shrink) {
  const float smallest = std::min({scale.x, scale.y, scale.z});
  return smallest > 0 ? std::max(0.f, 1.f - (1.f - max_shrink) / smallest) : 0.f;
}

std::vector<CollisionDepth> collisionDepths(const std::vector<SettleObject>& objects, const Polygon2& floor,
                                            float pitch, float floor_margin) {
  const Lattice lattice{pitch, glm::vec3(0.f)};
  const std::size_t n = objects.size();
  std::vector<OccupancyGrid> solids(n);
  std::vector<std::vector<glm::ivec3>> points(n);
  glm::ivec3 lo(std::numeric_limits<int>::max()), hi(std::numeric_limits<int>::min());  // (x, z) of all solids
  int widest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    solids[i] = solidVoxels(objects[i].mesh, lattice);
    const OccupancyGrid& g = solids[i];
    for (int z = 0; z < g.dims.z; ++z)
      for (int y = 0; y < g.dims.y; ++y)
        for (int x = 0; x < g.dims.x; ++x)
          if (g.data[g.offset(x, y, z)]) points[i].push_back(g.lo + glm::ivec3(x, y, z));
    if (points[i].empty()) continue;
    lo = glm::min(lo, g.lo);
    hi = glm::max(hi, g.lo + g.dims);
    widest = std::max({widest, g.dims.x, g.dims.z});
  }
  std::vector<CollisionDepth> depth(n);
  if (lo.x > hi.x) return depth;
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
  // The fewest steps along one of `dirs` after which `hit` holds for none of `pts`,
  // trying at most `most` steps; `most` where none frees it within them.
  auto steps = [&](const std::vector<glm::ivec3>& pts, int most, const auto& hit) {
    int best = most;
    for (const glm::ivec3& d : dirs)
      for (int k = 1; k < best; ++k)
        if (std::none_of(pts.begin(), pts.end(), [&](const glm::ivec3& p) { return hit(p + k * d); })) {
          best = k;
          break;
        }
    return best;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (points[i].empty()) continue;
    std::vector<std::size_t> partners;
    int deepest = 0, most = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || points[j].empty()) continue;
      auto in_j = [&](const glm::ivec3& c) { return solids[j].get(c) != 0; };
      if (std::none_of(points[i].begin(), points[i].end(), in_j)) continue;
      partners.push_back(j);
      // Past the two solids' extents along the axis, none is left shared.
      const glm::ivec3 span = solids[i].dims + solids[j].dims;
      most = std::max(most, std::max(span.x, span.z) + 1);
      deepest = std::max(deepest, steps(points[i], most, in_j));
    }
    const bool out = std::any_of(points[i].begin(), points[i].end(), outside);
    if (out) {
      most = std::max(most, pad);
      deepest = std::max(deepest, steps(points[i], pad, outside));
    }
    if (partners.empty() && !out) continue;
    depth[i].deepest = static_cast<float>(deepest) * pitch;
    const int clear = steps(points[i], most, [&](const glm::ivec3& c) {
      return outside(c) || std::any_of(partners.begin(), partners.end(),
                                       [&](std::size_t j) { return solids[j].get(c) != 0; });
    });
    depth[i].clear = static_cast<float>(clear) * pitch;
  }
  return depth;
}

std::vector<SettleMove> settleObjects(const std::vector<SettleObject>& objects, const Polygon2& floor,
                                      const std::vector<Mesh>& structure, const SettleOptions& opt) {
  const float pitch = opt.pitch;
  const Lattice lattice{pitch, glm::vec3(0.f)};
  const std::size_t n = objects.size();
  std::vector<SettleMove> out(n);
  if (n == 0) return out;
  std::vector<Move> current(n);

  // Each object's solid voxels; `core`: all six neighbours solid too (with contact_ok,
  // only cores collide with each other: two surface layers sharing voxels is contact).
  std::vector<std::vector<SolidVoxel>> points(n);
  Aabb all;  // lattice indices, as floats
  for (std::size_t i = 0; i < n; ++i) {
    const OccupancyGrid g = solidVoxels(objects[i].mesh, lattice);  // the evaluation's solids
    const OccupancyGrid core = opt.contact_ok || opt.structure_contact_ok ? erodeOnce(g) : g;
    for (int z = 0; z < g.dims.z; ++z)
      for (int y = 0; y < g.dims.y; ++y)
        for (int x = 0; x < g.dims.x; ++x) {
          const std::size_t k = g.offset(x, y, z);
          if (g.data[k])
            points[i].push_back({g.lo + glm::ivec3(x, y, z), glm::vec3(0.f), !opt.contact_ok || core.data[k] != 0,
                                 !opt.structure_contact_ok || core.data[k] != 0});
        }
    if (!g.data.empty()) {
      all.add(glm::vec3(g.lo));
      all.add(glm::vec3(g.lo + g.dims));
    }
  }
  if (all.empty()) return out;
  const int reach = static_cast<int>(std::ceil(opt.max_move / pitch)) + 2;
  const glm::ivec3 lo = glm::ivec3(all.lo) - reach, hi = glm::ivec3(all.hi) + reach;
  DenseGrid<std::uint16_t> count(lo, hi - lo, 0);
  DenseGrid<std::uint8_t> fixed(lo, hi - lo, 0);  // structure solid
  for (const Mesh& m : structure) {
    const OccupancyGrid g = solidVoxels(m, lattice);
    forEachShared(fixed, g, [&](const glm::ivec3& p) { fixed.at(p) |= g.at(p); });
  }
  // Columns outside the floor dilated by the margin (x, z over the grid).
  const int nx = hi.x - lo.x, nz = hi.z - lo.z;
  const std::vector<std::uint8_t> outside =
      outsideColumns(floor, glm::ivec2(lo.x, lo.z), glm::ivec2(nx, nz), pitch, opt.floor_margin);
  // Cost of one voxel landing at `c` (the object itself is not in `count`).
  auto voxelCost = [&](const glm::ivec3& c, const SolidVoxel& p) -> std::size_t {
    if (!count.contains(c)) return floor.empty() ? 0 : 1;
    std::size_t cost = (p.core && count.at(c) > 0) + (p.inner && fixed.at(c));
    if (!outside.empty()) cost += outside[static_cast<std::size_t>(c.z - lo.z) * nx + (c.x - lo.x)];
    return cost;
  };

  std::vector<Mapper> mappers(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Box& b = objects[i].box;
    mappers[i].pitch = pitch;
    mappers[i].r = yawMatrix(b.angle);
    mappers[i].rt = glm::transpose(mappers[i].r);
    mappers[i].pivot = b.position + mappers[i].r * glm::vec3(0.f, -b.size.y, 0.f);
    if (opt.max_shrink > 0 || opt.max_turn_deg > 0)  // else every move is a translation
      for (SolidVoxel& p : points[i]) p.local = mappers[i].local(p.v);
  }
  // With stay_supported, the translations (lattice steps) after which each object that
  // stands on the structure still stands on it at its height; worked out as asked.
  std::vector<const Mesh*> supports;
  if (opt.stay_supported)
    for (const Mesh& m : structure) supports.push_back(&m);
  std::vector<std::optional<float>> stands_at(n);  // its bottom, where it stands on the structure
  std::vector<std::map<std::pair<int, int>, bool>> supported_steps(n);
  for (std::size_t i = 0; i < n && !supports.empty(); ++i) {
    const Box& b = objects[i].box;
    const auto h = supportHeight(supports, {b.position.x, b.position.z}, b.position.y);
    if (h && std::abs(*h - (b.position.y - b.size.y)) <= pitch) stands_at[i] = b.position.y - b.size.y;
  }
  auto supportedAfter = [&](std::size_t i, const Move& m) {
    if (!stands_at[i]) return true;
    const auto key = std::make_pair(m.step.x, m.step.y);
    auto it = supported_steps[i].find(key);
    if (it == supported_steps[i].end()) {
      const Box& b = objects[i].box;
      const auto h = supportHeight(supports, {b.position.x + m.step.x * pitch, b.position.z + m.step.y * pitch},
                                   b.position.y);
      it = supported_steps[i].emplace(key, h && std::abs(*h - *stands_at[i]) <= pitch).first;
    }
    return it->second;
  };
  auto place = [&](std::size_t i, int delta) {
    for (const auto& p : points[i]) {
      if (!p.core) continue;
      const glm::ivec3 c = mappers[i](p, current[i]);
      if (count.contains(c)) count.at(c) = static_cast<std::uint16_t>(count.at(c) + delta);
    }
  };
  for (std::size_t i = 0; i < n; ++i) place(i, +1);
  auto costOf = [&](std::size_t i, const std::vector<SolidVoxel>& pts, const Move& m, std::size_t stop_at) {
    std::size_t cost = 0;
    for (const auto& p : pts) {
      cost += voxelCost(mappers[i](p, m), p);
      if (cost >= stop_at) break;
    }
    return cost;
  };

  // The candidate moves (translations within max_move × shrinks), each object's own list
  // ordered smallest first, where a move's size is its distance from the place the object
  // would rather be (its `preferred` offset: the anchor, for a model the fit moved off it)
  // plus its shrink: equal costs go to the smaller move.
  std::vector<Move> candidates;
  {
    const int r = static_cast<int>(std::floor(opt.max_move / pitch + 1e-4f));
    const int levels = std::max(1, opt.shrink_levels);
    std::vector<float> shrinks{1.f};
    for (int k = 1; k <= levels; ++k) shrinks.push_back(1.f - opt.max_shrink * static_cast<float>(k) / levels);
    const int ns = opt.max_shrink > 0 ? static_cast<int>(shrinks.size()) : 1;
    for (int a = -r; a <= r; ++a)
      for (int b = -r; b <= r; ++b) {
        if (pitch * std::sqrt(static_cast<float>(a * a + b * b)) > opt.max_move + 1e-5f) continue;
        for (int sx = 0; sx < ns; ++sx)
          for (int sy = 0; sy < (opt.shrink_height ? ns : 1); ++sy)
            for (int sz = 0; sz < ns; ++sz) {
              Move m;
              m.step = {a, b};
              m.scale = {shrinks[sx], shrinks[sy], shrinks[sz]};
              m.level = {sx, sy, sz};
              candidates.push_back(m);
            }
      }
  }
  const float max_turn = opt.max_turn_deg * static_cast<float>(M_PI / 180.0);
  auto sizeOf = [&](std::size_t i, const Move& m) {
    const glm::vec2 t = glm::vec2(m.step) * pitch - objects[i].preferred;
    const float shrink = (3.f - m.scale.x - m.scale.y - m.scale.z) / std::max(1e-6f, opt.max_shrink);
    const float turn = max_turn > 0 ? std::abs(m.yaw) / max_turn : 0.f;
    return (opt.max_move > 0 ? glm::length(t) / opt.max_move : 0.f) + shrink + turn;
  };
  std::vector<std::vector<Move>> moves(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float bound = objects[i].max_move < 0 ? opt.max_move : std::min(objects[i].max_move, opt.max_move);
    const float shrink_bound =
        objects[i].max_shrink < 0 ? opt.max_shrink : std::min(objects[i].max_shrink, opt.max_shrink);
    for (const Move& m : candidates)
      if (pitch * glm::length(glm::vec2(m.step)) <= bound + 1e-5f &&
          1.f - std::min({m.scale.x, m.scale.y, m.scale.z}) <= shrink_bound + 1e-6f)
        moves[i].push_back(m);
    const std::size_t translations = moves[i].size();
    for (float yaw : squaringTurns(objects[i].box.angle, floor, max_turn))
      for (std::size_t k = 0; k < translations; ++k) {
        Move m = moves[i][k];
        m.yaw = yaw;
        m.turn = yawMatrix(yaw);
        moves[i].push_back(m);
      }
    for (Move& m : moves[i]) m.size = sizeOf(i, m);
    std::stable_sort(moves[i].begin(), moves[i].end(), [](const Move& x, const Move& y) { return x.size < y.size; });
    current[i].size = sizeOf(i, current[i]);
  }

  // Danger zones: other solids' bounds, the structure's and the walls, grown by what a
  // move can reach; voxels away from all of them cost nothing under any move.
  std::vector<Aabb> bounds(n);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& p : points[i]) bounds[i].add(glm::vec3(p.v));
  Aabb fixed_bounds;
  for (int z = 0; z < fixed.dims.z; ++z)
    for (int y = 0; y < fixed.dims.y; ++y)
      for (int x = 0; x < fixed.dims.x; ++x)
        if (fixed.data[fixed.offset(x, y, z)]) fixed_bounds.add(glm::vec3(fixed.lo + glm::ivec3(x, y, z)));
  auto swingOf = [&](std::size_t i) {
    return 2.f * glm::length(glm::vec2(objects[i].box.size.x, objects[i].box.size.z)) * std::sin(max_turn);
  };
  float max_swing = 0.f;
  for (std::size_t i = 0; i < n; ++i) max_swing = std::max(max_swing, swingOf(i));
  auto atRisk = [&](std::size_t i) {
    // Both this object and the other may move by max_move, and turn (a corner swings by
    // less than twice its box's half diagonal times the sine of the turn).
    const float grow_m = 2.f * opt.max_move + opt.max_shrink * 2.f * glm::length(objects[i].box.size) + swingOf(i) +
                         max_swing + 2.f * pitch;
    const float g = grow_m / pitch;
    std::vector<SolidVoxel> pts;
    for (const auto& p : points[i]) {
      const glm::vec3 q(p.v);
      bool risk = false;
      auto near = [&](const Aabb& b) {
        return !b.empty() && q.x >= b.lo.x - g && q.x <= b.hi.x + g && q.y >= b.lo.y - g && q.y <= b.hi.y + g &&
               q.z >= b.lo.z - g && q.z <= b.hi.z + g;
      };
      for (std::size_t j = 0; j < n && !risk; ++j) risk = j != i && near(bounds[j]);
      if (!risk) risk = near(fixed_bounds);
      if (!risk && !floor.empty()) {
        const glm::vec2 w((q.x + 0.5f) * pitch, (q.z + 0.5f) * pitch);
        risk = !pointInPolygon(floor, w) || distanceToPolygonBoundary(floor, w) <= grow_m + opt.floor_margin;
      }
      if (risk) pts.push_back(p);
    }
    return pts;
  };
  std::vector<std::vector<SolidVoxel>> risky(n);
  for (std::size_t i = 0; i < n; ++i) risky[i] = atRisk(i);

  auto fullCost = [&](std::size_t i) {
    place(i, -1);
    const std::size_t c = costOf(i, risky[i], current[i], static_cast<std::size_t>(-1));
    place(i, +1);
    return c;
  };
  for (std::size_t i = 0; i < n; ++i) {
    out[i].cost_before = fullCost(i);
    out[i].voxels = points[i].size();
  }

  // With free_only, a place is free where the object's solid meets no other object's
  // and nothing outside the floor, and the structure no more than where it stands (a
  // shelf item's solid meets the board it stands on wherever it stands on it).
  auto structureCost = [&](std::size_t i, const Move& m) {
    std::size_t c = 0;
    for (const auto& p : risky[i]) {
      const glm::ivec3 q = mappers[i](p, m);
      c += p.inner && count.contains(q) && fixed.at(q);
    }
    return c;
  };
  auto freeAt = [&](std::size_t i, const Move& m, std::size_t tolerated) {
    std::size_t structure = 0;
    for (const auto& p : risky[i]) {
      const glm::ivec3 c = mappers[i](p, m);
      if (!count.contains(c)) {
        if (!floor.empty()) return false;
        continue;
      }
      if ((p.core && count.at(c) > 0) ||
          (!outside.empty() && outside[static_cast<std::size_t>(c.z - lo.z) * nx + (c.x - lo.x)]))
        return false;
      structure += p.inner && fixed.at(c);
      if (structure > tolerated) return false;
    }
    return true;
  };

  // With jumps, a round moves one object: of those that collide, the one whose nearest
  // place of fewer collisions is nearest (one that frees it first; of equal ones the
  // smaller object's) goes there: a chair under a table's top goes out from under it,
  // and the table stays.
  for (int round = 0; opt.jumps && round < opt.rounds; ++round) {
    std::size_t who = n;
    Move to;
    bool to_frees = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (moves[i].size() <= 1) continue;
      place(i, -1);
      const std::size_t was = costOf(i, risky[i], current[i], static_cast<std::size_t>(-1));
      std::size_t best_cost = was;
      Move best = current[i];
      const std::size_t tolerated = opt.free_only ? structureCost(i, current[i]) : 0;
      if (opt.free_only && freeAt(i, current[i], tolerated)) {  // freed where it is (another moved)
        place(i, +1);
        continue;
      }
      for (const Move& m : moves[i]) {  // smallest first
        if (best_cost == 0) break;
        if (opt.free_only) {
          if (freeAt(i, m, tolerated) && supportedAfter(i, m)) {
            best_cost = 0;
            best = m;
          }
          continue;
        }
        const std::size_t c = costOf(i, risky[i], m, best_cost);
        if (c < best_cost && supportedAfter(i, m)) {
          best_cost = c;
          best = m;
        }
      }
      place(i, +1);
      if (best_cost >= was) continue;
      // Of equal moves the smaller object's (fewer solid voxels): a chair gives way to a table.
      const bool frees = best_cost == 0;
      const bool nearer = who == n || best.size < to.size - 1e-6f ||
                          (best.size < to.size + 1e-6f && points[i].size() < points[who].size());
      if ((frees && !to_frees) || (frees == to_frees && nearer)) {
        who = i;
        to = best;
        to_frees = frees;
      }
    }
    if (who == n) break;
    place(who, -1);
    current[who] = to;
    place(who, +1);
  }

  for (int round = 0; !opt.jumps && round < opt.rounds; ++round) {
    std::vector<std::size_t> cost(n), order;
    for (std::size_t i = 0; i < n; ++i) {
      cost[i] = fullCost(i);
      // Those that collide, and those that could come closer to where they would rather be.
      if (cost[i] > 0 || current[i].size > moves[i].front().size + 1e-6f) order.push_back(i);
    }
    if (order.empty()) break;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    bool changed = false;
    for (std::size_t i : order) {
      place(i, -1);
      std::size_t best_cost = costOf(i, risky[i], current[i], static_cast<std::size_t>(-1));
      Move best = current[i];
      if (opt.gradual_shrink) {
        // A level a round per axis towards the deeper shrink of least cost (the smallest
        // of those): two objects that meet shrink in turn, both giving way.
        // Its aim: the fewest collisions plus shrink_cost per solid voxel given up (of
        // equal totals the least shrink: moves come smallest first).
        auto lostCost = [&](const Move& m) {
          return opt.shrink_cost * static_cast<float>(points[i].size()) * (1.f - m.scale.x * m.scale.y * m.scale.z);
        };
        Move target = current[i];
        float target_total = static_cast<float>(best_cost) + lostCost(current[i]);
        for (const Move& m : moves[i]) {
          if (m.step != current[i].step || m.yaw != current[i].yaw || glm::any(glm::lessThan(m.level, current[i].level)))
            continue;
          const float room = target_total - lostCost(m);  // the collisions it may leave and still win
          if (room <= 0.f) continue;
          const std::size_t c = costOf(i, risky[i], m, static_cast<std::size_t>(std::ceil(room)));
          if (static_cast<float>(c) < room) {
            target_total = static_cast<float>(c) + lostCost(m);
            target = m;
          }
        }
        const glm::ivec3 next = current[i].level + glm::min(target.level - current[i].level, glm::ivec3(1));
        for (const Move& m : moves[i])
          if (m.step == current[i].step && m.yaw == current[i].yaw && m.level == next) best = m;
      } else {
        for (const Move& m : moves[i]) {
          if (best_cost == 0 && m.size >= best.size) break;
          // One lattice step a round: two objects that meet both give way, half each.
          if (std::abs(m.step.x - current[i].step.x) > 1 || std::abs(m.step.y - current[i].step.y) > 1) continue;
          const std::size_t c = costOf(i, risky[i], m, best_cost + 1);
          if ((c < best_cost || (c == best_cost && m.size < best.size)) && supportedAfter(i, m)) {
            best_cost = c;
            best = m;
            if (c == 0) break;  // moves come smallest first
          }
        }
      }
      changed |= best.step != current[i].step || best.scale != current[i].scale || best.yaw != current[i].yaw;
      current[i] = best;
      place(i, +1);
    }
    if (!changed) break;
  }

  for (std::size_t i = 0; i < n; ++i) {
    out[i].translation = glm::vec3(current[i].step.x * pitch, 0.f, current[i].step.y * pitch);
    out[i].scale = current[i].scale;
    out[i].yaw = current[i].yaw;
    out[i].cost_after = fullCost(i);
  }
  return out;
}

}  // namespace voxscene
