#include "voxscene/retrieve/voxel_fit.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/voxel/distance_transform.h"

namespace voxscene {

const char* toString(FitPlacement p) {
  switch (p) {
    case FitPlacement::kAnchor:
      return "anchor";
    case FitPlacement::kAnchorShifted:
      return "anchor_shifted";
    case FitPlacement::kAnchorSizeAtVoxels:
      return "anchor_size_at_voxels";
    case FitPlacement::kVoxels:
      return "voxels";
  }
  return "?";
}

FineSolid::FineSolid(const Mesh& raw_mesh, float layout_voxel, const VoxelizeOptions& vox, int divisions)
    : pitch_(layout_voxel / static_cast<float>(std::max(1, divisions))) {
  VoxelizeOptions fine = vox;
  fine.surface_band = 0.87f;  // the fine solid's own surface: one fine voxel thick
  const OccupancyGrid occ = voxelizeMesh(raw_mesh, Lattice{pitch_, glm::vec3(0.f)}, fine);
  // Padding: the layout band (b <= 1 layout voxel) plus the largest shrink's reach.
  const int pad = 2 * std::max(1, divisions) + 2;
  lo_ = occ.lo - pad;
  dims_ = occ.dims + 2 * pad;
  std::vector<std::uint8_t> padded(static_cast<std::size_t>(dims_.x) * dims_.y * dims_.z, 0);
  for (int z = 0; z < occ.dims.z; ++z)
    for (int y = 0; y < occ.dims.y; ++y)
      for (int x = 0; x < occ.dims.x; ++x)
        if (occ.data[occ.offset(x, y, z)])
          padded[(static_cast<std::size_t>(z + pad) * dims_.y + (y + pad)) * dims_.x + (x + pad)] = 1;
  const std::vector<std::uint32_t> sq = squaredDistanceTransform(padded, dims_.x, dims_.y, dims_.z);
  dist_.resize(sq.size());
  // Centre-to-centre distance minus half a fine voxel: the distance to the solid's cells.
  for (std::size_t i = 0; i < sq.size(); ++i)
    dist_[i] = sq[i] ? std::max(0.f, std::sqrt(static_cast<float>(sq[i])) - 0.5f) * pitch_ : 0.f;
}

float FineSolid::distance(const glm::vec3& p) const {
  const glm::ivec3 l = glm::ivec3(glm::floor(p / pitch_)) - lo_;
  if (l.x < 0 || l.y < 0 || l.z < 0 || l.x >= dims_.x || l.y >= dims_.y || l.z >= dims_.z) return 1e9f;
  return dist_[(static_cast<std::size_t>(l.z) * dims_.y + l.y) * dims_.x + l.x];
}

namespace {

// One layout voxel near the object, classified once.
struct RegionVoxel {
  glm::vec3 centre;        // room frame
  bool own = false;        // the object's voxel (V)
  bool allowed = false;    // free or own: counted in the IoU
  bool forbidden = false;  // structure or the interior of another object (X)
};

struct Score {
  double value = -1e30;
  double iou = 0;
  std::size_t collisions = 0;
};

// The layout voxels within `reach` (room frame) that a model's band may take, classified
// once; `own_total`: the object's voxels among them (all of them, where reach covers its
// voxels' box).
struct FitRegion {
  std::vector<RegionVoxel> voxels;
  std::size_t own_total = 0;
};

FitRegion fitRegion(const InstanceGrid& grid, std::int32_t id, const Aabb& reach, const Polygon2& floor) {
  const Lattice& L = grid.lattice();
  const glm::ivec3 lo = glm::max(L.indexOf(reach.lo), grid.lo());
  const glm::ivec3 hi = glm::min(L.indexOf(reach.hi), grid.lo() + grid.dims() - 1);
  auto taken = [&](const glm::ivec3& v) {
    const std::int32_t o = grid.id(v, InstanceGrid::kStructure);
    return o != InstanceGrid::kFree && o != id;
  };
  FitRegion region;
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const glm::ivec3 v(x, y, z);
        RegionVoxel r;
        r.centre = L.centre(v);
        const std::int32_t o = grid.id(v);
        r.own = o == id;
        r.allowed = o == id || o == InstanceGrid::kFree;
        // Outside the floor polygon is forbidden: a room's walls (its structure there),
        // the air beside a shelf (whose floor is its footprint). Voxelised structure
        // inside the floor (a shelf's boards, a column) and other objects: only their
        // interior (every neighbour taken) is forbidden; their outer layer is the band
        // of a surface one may touch (a board's top).
        if (!floor.empty() && !pointInPolygon(floor, glm::vec2(r.centre.x, r.centre.z))) {
          r.forbidden = true;
        } else if (o != InstanceGrid::kFree && o != id) {
          static const std::array<glm::ivec3, 6> n6 = {glm::ivec3(1, 0, 0), glm::ivec3(-1, 0, 0),
                                                       glm::ivec3(0, 1, 0), glm::ivec3(0, -1, 0),
                                                       glm::ivec3(0, 0, 1), glm::ivec3(0, 0, -1)};
          r.forbidden = std::all_of(n6.begin(), n6.end(), [&](const glm::ivec3& d) { return taken(v + d); });
        }
        if (r.own || r.allowed || r.forbidden) region.voxels.push_back(r);
        region.own_total += r.own;
      }
  return region;
}

// The model in box `b`: (|M ∩ V| − λ |C ∩ X|) / |M ∪ V| over the region (voxel_fit.h).
Score scoreBox(const FitRegion& region, const FineSolid& solid, const glm::vec3& raw_centre,
               const glm::vec3& half_raw, const Box& b, float band_m, float collision_weight) {
  const glm::vec3 sc = glm::max(b.size, glm::vec3(1e-6f)) / half_raw;
  const float sc_mean = (sc.x + sc.y + sc.z) / 3.f;
  std::size_t inter = 0, model = 0, collisions = 0;
  for (const auto& r : region.voxels) {
    const glm::vec3 p = raw_centre + b.toLocal(r.centre) / sc;
    const float d = solid.distance(p) * sc_mean;
    const bool in_band = d <= band_m;
    if (r.allowed && in_band) {
      ++model;
      inter += r.own;
    }
    if (r.forbidden && d == 0.f) ++collisions;
  }
  Score out;
  const double uni = static_cast<double>(model + region.own_total - inter);
  out.iou = uni > 0 ? static_cast<double>(inter) / uni : 0.0;
  out.collisions = collisions;
  out.value = uni > 0 ? (static_cast<double>(inter) - collision_weight * collisions) / uni : -1e30;
  return out;
}

// Every layout voxel whose centre the band of a model in `b`, grown by `grow` metres per
// side, can reach, added to `reach`.
void addReach(Aabb& reach, Box b, const glm::vec3& grow) {
  b.size += grow;
  for (const auto& c : b.corners()) reach.add(c);
}

}  // namespace

VoxelFit fitToVoxels(const FineSolid& solid, const glm::vec3& raw_centre, const glm::vec3& raw_half,
                     const InstanceGrid& grid, std::int32_t id, const Box& initial, float band,
                     const Polygon2& floor, const VoxelFitOptions& opt, const Box* anchor) {
  const bool room = !floor.empty();
  const Lattice& L = grid.lattice();
  const float s = L.voxel_size;
  const glm::vec3 half_raw = glm::max(raw_half, glm::vec3(1e-6f));

  // The region: every layout voxel any candidate's band can reach.
  Aabb reach;
  addReach(reach, initial, initial.size * (opt.max_grow - 1.f) + glm::vec3(2.f * s));
  if (anchor) addReach(reach, *anchor, glm::vec3(2.f * s + opt.anchor_reach));
  const FitRegion region = fitRegion(grid, id, reach, floor);
  auto taken = [&](const glm::ivec3& v) {
    const std::int32_t o = grid.id(v, InstanceGrid::kStructure);
    return o != InstanceGrid::kFree && o != id;
  };

  const float band_m = band * s;
  // Candidate: faces lo/hi (object frame of `initial`, relative to its centre).
  auto evaluateBox = [&](const Box& b) {
    return scoreBox(region, solid, raw_centre, half_raw, b, band_m, opt.collision_weight);
  };
  auto evaluate = [&](const glm::vec3& flo, const glm::vec3& fhi) {
    Box b = initial;
    b.position = initial.toWorld(0.5f * (flo + fhi));
    b.size = 0.5f * (fhi - flo);
    return evaluateBox(b);
  };

  // Does the object rest on something? Then its bottom stays.
  bool rests = false;
  {
    const float bottom = initial.position.y - initial.size.y;
    if (room && bottom <= 0.5f * s) rests = true;
    const glm::ivec3 below = L.indexOf(glm::vec3(initial.position.x, bottom - 0.5f * s, initial.position.z));
    if (taken(below)) rests = true;
  }

  glm::vec3 flo = -initial.size, fhi = initial.size;
  VoxelFit out;
  Score best = evaluate(flo, fhi);
  out.initial_iou = best.iou;
  if (anchor) {
    Box a = *anchor;
    // An object on the floor stands on it: the anchor keeps its centre height and its box
    // reaches down to y = 0 (a planner's centre height errs less than its height: an
    // anchor sunk into the floor or floating above it is mostly a wrong size). Only an
    // anchor that floats higher than its own height keeps that height, set on the floor.
    // On anything else (a board, another object) the anchor's own bottom stays: the
    // support is known only to a voxel there (its voxels reach a band above it).
    const float bottom = initial.position.y - initial.size.y;
    if (room && rests && bottom <= 1e-4f) {
      if (a.position.y <= 2.f * a.size.y && a.position.y > 0.25f * s)
        a.size.y = a.position.y;
      else
        a.position.y = a.size.y;
    }
    // The anchor, else the nearest shift of it (x/z, quarter voxels, up to
    // anchor_reach) that collides with nothing.
    std::vector<glm::vec2> shifts;
    const int r = static_cast<int>(std::floor(opt.anchor_reach / (0.25f * s) + 1e-4f));
    for (int i = -r; i <= r; ++i)
      for (int k = -r; k <= r; ++k)
        if (i * i + k * k <= r * r) shifts.emplace_back(i * 0.25f * s, k * 0.25f * s);
    std::stable_sort(shifts.begin(), shifts.end(),
                     [](const glm::vec2& x, const glm::vec2& y) { return glm::dot(x, x) < glm::dot(y, y); });
    for (const glm::vec2& t : shifts) {
      Box c = a;
      c.position += glm::vec3(t.x, 0.f, t.y);
      const Score sa = evaluateBox(c);
      if (sa.collisions == 0) {
        out.box = c;
        out.iou = sa.iou;
        out.placement = t == glm::vec2(0.f) ? FitPlacement::kAnchor : FitPlacement::kAnchorShifted;
        return out;
      }
    }
    // The anchor's box (the planner's size: unbiased, where the voxels' box is not)
    // moved to where it best matches the voxels, around their centre.
    Score best_c;
    Box best_box = a;
    for (const glm::vec2& t : shifts) {
      Box c = a;
      c.position.x = initial.position.x + t.x;
      c.position.z = initial.position.z + t.y;
      const Score sc = evaluateBox(c);
      if (sc.value > best_c.value + 1e-9) {
        best_c = sc;
        best_box = c;
      }
    }
    // Taken wherever it goes: the planner's size still, where it best matches the voxels
    // (at the anchor, where no position within reach meets them). Its collisions are the
    // passes at the CAD solids' to undo: they see the other models, where this test saw
    // only their voxels, and shrink it as a last resort (result_retrieval.cpp).
    const bool at_voxels = best_c.iou > 0;
    const Score at = at_voxels ? best_c : evaluateBox(a);
    out.box = at_voxels ? best_box : a;
    out.iou = at.iou;
    out.collisions = at.collisions;
    out.placement = at_voxels ? FitPlacement::kAnchorSizeAtVoxels : FitPlacement::kAnchor;
    return out;
  }
  const glm::vec3 min_half = initial.size / opt.max_grow, max_half = initial.size * opt.max_grow;
  // Per face, a line search over its whole range (quarter-voxel steps), sweeps until
  // nothing changes; then eighth-voxel steps. One face at a time would stop in a local
  // optimum where leaving a neighbour's interior first costs matched voxels.
  auto tryFace = [&](int a, int face, float offset) {
    glm::vec3 nlo = flo, nhi = fhi;
    (face ? nhi : nlo)[a] = offset;
    const float h = 0.5f * (nhi[a] - nlo[a]);
    if (h < std::max(min_half[a], 0.25f * s) || h > max_half[a]) return false;
    const Score sc = evaluate(nlo, nhi);
    if (sc.value <= best.value + 1e-9) return false;
    best = sc;
    flo = nlo;
    fhi = nhi;
    return true;
  };
  for (int sweep = 0; sweep < 4; ++sweep) {
    bool improved = false;
    for (int a = 0; a < 3; ++a)
      for (int face = 0; face < 2; ++face) {
        if (a == 1 && face == 0 && rests) continue;
        const float at = face ? fhi[a] : flo[a];
        const float lo_lim =
            face ? flo[a] + 2.f * min_half[a] : flo[a] - 2.f * (max_half[a] - 0.5f * (fhi[a] - flo[a]));
        const float hi_lim = face ? flo[a] + 2.f * max_half[a] : fhi[a] - 2.f * min_half[a];
        for (float off = lo_lim; off <= hi_lim + 1e-6f; off += 0.25f * s)
          if (std::abs(off - at) > 1e-6f) improved |= tryFace(a, face, off);
      }
    if (!improved) break;
  }
  for (int sweep = 0; sweep < 4; ++sweep) {
    bool improved = false;
    for (int a = 0; a < 3; ++a)
      for (int face = 0; face < 2; ++face) {
        if (a == 1 && face == 0 && rests) continue;
        for (float dir : {-1.f, 1.f}) improved |= tryFace(a, face, (face ? fhi[a] : flo[a]) + dir * 0.125f * s);
      }
    if (!improved) break;
  }
  out.box = initial;
  out.box.position = initial.toWorld(0.5f * (flo + fhi));
  out.box.size = 0.5f * (fhi - flo);
  out.iou = best.iou;
  out.collisions = best.collisions;
  out.placement = FitPlacement::kVoxels;
  return out;
}

}  // namespace voxscene

namespace voxscene {

double voxelIou(const FineSolid& solid, const glm::vec3& raw_centre, const glm::vec3& raw_half,
                const InstanceGrid& grid, std::int32_t id, const Box& voxels_box, const Box& box, float band,
                const Polygon2& floor) {
  const float s = grid.lattice().voxel_size;
  Aabb reach;
  addReach(reach, voxels_box, glm::vec3(2.f * s));  // every voxel of the object's
  addReach(reach, box, glm::vec3(2.f * s));
  const FitRegion region = fitRegion(grid, id, reach, floor);
  return scoreBox(region, solid, raw_centre, glm::max(raw_half, glm::vec3(1e-6f)), box, band * s, 0.f).iou;
}

}  // namespace voxscene
