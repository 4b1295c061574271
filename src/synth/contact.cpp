// The contact world of room furniture (synth_detail.h): boxes first, eroded fine solids
// where the boxes overlap by more than the tolerance.
#include <algorithm>

#include "synth/synth_detail.h"

namespace voxscene::synth {

bool ContactWorld::fits(const Item& item) const {
  std::shared_ptr<const OccupancyGrid> mine;
  for (const Item& other : items_) {
    const glm::vec3 overlap = glm::min(item.box.hi, other.box.hi) - glm::max(item.box.lo, other.box.lo);
    // Boxes apart, touching or overlapping by at most the tolerance on some axis: the
    // meshes inside them cannot interpenetrate by more.
    if (std::min({overlap.x, overlap.y, overlap.z}) <= tolerance_) continue;
    // A chair's box under the table's: the meshes decide. Grids are fetched (voxelised
    // on first use) only here, so most models never need one.
    if (!mine) mine = cores_.get(item.model->id, item.k, item.residue_q);
    const auto theirs = cores_.get(other.model->id, other.k, other.residue_q);
    const glm::ivec3 a0 = mine->lo + item.shift, b0 = theirs->lo + other.shift;
    const glm::ivec3 lo = glm::max(a0, b0), hi = glm::min(a0 + mine->dims, b0 + theirs->dims);
    for (int z = lo.z; z < hi.z; ++z)
      for (int y = lo.y; y < hi.y; ++y)
        for (int x = lo.x; x < hi.x; ++x)
          if (mine->data[mine->offset(x - a0.x, y - a0.y, z - a0.z)] &&
              theirs->data[theirs->offset(x - b0.x, y - b0.y, z - b0.z)])
            return false;
  }
  return true;
}

namespace {

// Whether the segment a–b meets the open rectangle (lo, hi) (Liang–Barsky clipping).
bool segmentMeetsRect(glm::vec2 a, glm::vec2 b, glm::vec2 lo, glm::vec2 hi) {
  float t0 = 0.f, t1 = 1.f;
  const glm::vec2 d = b - a;
  const float p[4] = {-d.x, d.x, -d.y, d.y};
  const float q[4] = {a.x - lo.x, hi.x - a.x, a.y - lo.y, hi.y - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.f) {
      if (q[i] <= 0.f) return false;  // parallel, on or outside that side
      continue;
    }
    const float t = q[i] / p[i];
    if (p[i] < 0.f) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 >= t1) return false;
  }
  return true;
}

}  // namespace

bool footprintInFloor(const Polygon2& floor, const Aabb& box) {
  const glm::vec2 lo(box.lo.x, box.lo.z), hi(box.hi.x, box.hi.z);
  for (const glm::vec2 c : {lo, hi, glm::vec2(lo.x, hi.y), glm::vec2(hi.x, lo.y)})
    if (!pointInPolygon(floor, c)) return false;
  // An outline edge through the rectangle; 0.1 mm in, so a wall touching a side passes.
  const glm::vec2 e(1e-4f);
  for (std::size_t i = 0; i < floor.size(); ++i)
    if (segmentMeetsRect(floor[i], floor[(i + 1) % floor.size()], lo + e, hi - e)) return false;
  return true;
}

}  // namespace voxscene::synth
