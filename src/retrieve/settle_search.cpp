#include "retrieve/settle_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "voxscene/geometry/squaring.h"
#include "voxscene/voxel/solid_voxels.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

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

SettleSearch::SettleSearch(const std::vector<SettleObject>& objects, const Polygon2& floor,
                           const std::vector<Mesh>& structure, const SettleOptions& opt)
    : objects_(objects),
      floor_(floor),
      opt_(opt),
      pitch_(opt.pitch),
      max_turn_(opt.max_turn_deg * static_cast<float>(M_PI / 180.0)),
      n_(objects.size()),
      current_(objects.size()),
      points_(objects.size()),
      risky_(objects.size()) {
  voxelizeObjects();
  if (all_.empty()) return;
  buildOccupancy(structure);
  prepareMoves();
  findSupports(structure);
  for (std::size_t i = 0; i < n_; ++i) place(i, +1);
  findRiskyVoxels();
}

void SettleSearch::voxelizeObjects() {
  // Each object's solid voxels; `core`: all six neighbours solid too (with contact_ok,
  // only cores collide with each other: two surface layers sharing voxels is contact).
  const Lattice lattice{pitch_, glm::vec3(0.f)};
  for (std::size_t i = 0; i < n_; ++i) {
    const OccupancyGrid g = solidVoxels(objects_[i].mesh, lattice);  // the evaluation's solids
    const OccupancyGrid core = erodeOnce(g);
    for (int z = 0; z < g.dims.z; ++z)
      for (int y = 0; y < g.dims.y; ++y)
        for (int x = 0; x < g.dims.x; ++x) {
          const std::size_t k = g.offset(x, y, z);
          if (g.data[k]) {
            const bool interior = core.data[k] != 0;
            points_[i].push_back({g.lo + glm::ivec3(x, y, z), glm::vec3(0.f), !opt_.contact_ok || interior,
                                  !opt_.structure_contact_ok || interior, interior});
          }
        }
    if (!g.data.empty()) {
      all_.add(glm::vec3(g.lo));
      all_.add(glm::vec3(g.lo + g.dims));
    }
  }
}

void SettleSearch::buildOccupancy(const std::vector<Mesh>& structure) {
  const Lattice lattice{pitch_, glm::vec3(0.f)};
  const int reach = static_cast<int>(std::ceil(opt_.max_move / pitch_)) + 2;
  lo_ = glm::ivec3(all_.lo) - reach;
  const glm::ivec3 hi = glm::ivec3(all_.hi) + reach;
  count_ = DenseGrid<std::uint16_t>(lo_, hi - lo_, 0);
  // The structure's shell (as the physics engine sees it; filled, every item in a closed
  // compartment collided everywhere and no move could part it from a panel), and
  // where the shell is thick, its interior.
  fixed_ = DenseGrid<std::uint8_t>(lo_, hi - lo_, 0);
  for (const Mesh& m : structure) {
    const OccupancyGrid g = shellVoxels(m, lattice);
    const OccupancyGrid in = erodeOnce(g);
    forEachShared(fixed_, g, [&](const glm::ivec3& p) {
      if (g.at(p)) fixed_.at(p) = std::max(fixed_.at(p), in.at(p) ? kStructureInterior : kStructureShell);
    });
  }
  // Columns outside the floor dilated by the margin (x, z over the grid).
  nx_ = hi.x - lo_.x;
  const int nz = hi.z - lo_.z;
  outside_ = outsideColumns(floor_, glm::ivec2(lo_.x, lo_.z), glm::ivec2(nx_, nz), pitch_, opt_.floor_margin);
}

void SettleSearch::prepareMoves() {
  mappers_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    const Box& b = objects_[i].box;
    mappers_[i].pitch = pitch_;
    mappers_[i].r = yawMatrix(b.angle);
    mappers_[i].rt = glm::transpose(mappers_[i].r);
    mappers_[i].pivot = b.position + mappers_[i].r * glm::vec3(0.f, -b.size.y, 0.f);
    if (opt_.max_shrink > 0 || opt_.max_turn_deg > 0)  // else every move is a translation
      for (SolidVoxel& p : points_[i]) p.local = mappers_[i].local(p.v);
  }
  // The candidate moves (translations within max_move × shrinks), each object's own list
  // ordered smallest first, where a move's size is its distance from the place the object
  // would rather be (its `preferred` offset: the anchor, for a model the fit moved off it)
  // plus its shrink: equal costs go to the smaller move.
  std::vector<Move> candidates;
  const int r = static_cast<int>(std::floor(opt_.max_move / pitch_ + 1e-4f));
  const int levels = std::max(1, opt_.shrink_levels);
  std::vector<float> shrinks{1.f};
  for (int k = 1; k <= levels; ++k) shrinks.push_back(1.f - opt_.max_shrink * static_cast<float>(k) / levels);
  const int ns = opt_.max_shrink > 0 ? static_cast<int>(shrinks.size()) : 1;
  for (int a = -r; a <= r; ++a)
    for (int b = -r; b <= r; ++b) {
      if (pitch_ * std::sqrt(static_cast<float>(a * a + b * b)) > opt_.max_move + 1e-5f) continue;
      for (int sx = 0; sx < ns; ++sx)
        for (int sy = 0; sy < (opt_.shrink_height ? ns : 1); ++sy)
          for (int sz = 0; sz < ns; ++sz) {
            Move m;
            m.step = {a, b};
            m.scale = {shrinks[sx], shrinks[sy], shrinks[sz]};
            m.level = {sx, sy, sz};
            candidates.push_back(m);
          }
    }
  moves_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    const float bound = objects_[i].max_move < 0 ? opt_.max_move : std::min(objects_[i].max_move, opt_.max_move);
    const float shrink_bound =
        objects_[i].max_shrink < 0 ? opt_.max_shrink : std::min(objects_[i].max_shrink, opt_.max_shrink);
    for (const Move& m : candidates)
      if (pitch_ * glm::length(glm::vec2(m.step)) <= bound + 1e-5f &&
          1.f - std::min({m.scale.x, m.scale.y, m.scale.z}) <= shrink_bound + 1e-6f)
        moves_[i].push_back(m);
    const std::size_t translations = moves_[i].size();
    for (float yaw : squaringTurns(objects_[i].box.angle, floor_, max_turn_))
      for (std::size_t k = 0; k < translations; ++k) {
        Move m = moves_[i][k];
        m.yaw = yaw;
        m.turn = yawMatrix(yaw);
        moves_[i].push_back(m);
      }
    for (Move& m : moves_[i]) m.size = sizeOf(i, m);
    std::stable_sort(moves_[i].begin(), moves_[i].end(), [](const Move& x, const Move& y) { return x.size < y.size; });
    current_[i].size = sizeOf(i, current_[i]);
  }
}

void SettleSearch::findSupports(const std::vector<Mesh>& structure) {
  // With stay_supported, the translations (lattice steps) after which each object that
  // stands on the structure still stands on it at its height; worked out as asked.
  if (opt_.stay_supported)
    for (const Mesh& m : structure) supports_.push_back(&m);
  stands_at_.assign(n_, std::nullopt);  // its bottom, where it stands on the structure
  supported_steps_.assign(n_, {});
  for (std::size_t i = 0; i < n_ && !supports_.empty(); ++i) {
    const Box& b = objects_[i].box;
    const auto h = supportHeight(supports_, {b.position.x, b.position.z}, b.position.y);
    if (h && std::abs(*h - (b.position.y - b.size.y)) <= pitch_) stands_at_[i] = b.position.y - b.size.y;
  }
}

float SettleSearch::swingOf(std::size_t i) const {
  return 2.f * glm::length(glm::vec2(objects_[i].box.size.x, objects_[i].box.size.z)) * std::sin(max_turn_);
}

void SettleSearch::findRiskyVoxels() {
  // Danger zones: other solids' bounds, the structure's and the walls, grown by what a
  // move can reach; voxels away from all of them cost nothing under any move.
  std::vector<Aabb> bounds(n_);
  for (std::size_t i = 0; i < n_; ++i)
    for (const auto& p : points_[i]) bounds[i].add(glm::vec3(p.v));
  Aabb fixed_bounds;
  for (int z = 0; z < fixed_.dims.z; ++z)
    for (int y = 0; y < fixed_.dims.y; ++y)
      for (int x = 0; x < fixed_.dims.x; ++x)
        if (fixed_.data[fixed_.offset(x, y, z)]) fixed_bounds.add(glm::vec3(fixed_.lo + glm::ivec3(x, y, z)));
  float max_swing = 0.f;
  for (std::size_t i = 0; i < n_; ++i) max_swing = std::max(max_swing, swingOf(i));
  for (std::size_t i = 0; i < n_; ++i) {
    // Both this object and the other may move by max_move, and turn (a corner swings by
    // less than twice its box's half diagonal times the sine of the turn).
    const float grow_m = 2.f * opt_.max_move + opt_.max_shrink * 2.f * glm::length(objects_[i].box.size) +
                         swingOf(i) + max_swing + 2.f * pitch_;
    const float g = grow_m / pitch_;
    for (const auto& p : points_[i]) {
      const glm::vec3 q(p.v);
      bool risk = false;
      auto near = [&](const Aabb& b) {
        return !b.empty() && q.x >= b.lo.x - g && q.x <= b.hi.x + g && q.y >= b.lo.y - g && q.y <= b.hi.y + g &&
               q.z >= b.lo.z - g && q.z <= b.hi.z + g;
      };
      for (std::size_t j = 0; j < n_ && !risk; ++j) risk = j != i && near(bounds[j]);
      if (!risk) risk = near(fixed_bounds);
      if (!risk && !floor_.empty()) {
        const glm::vec2 w((q.x + 0.5f) * pitch_, (q.z + 0.5f) * pitch_);
        risk = !pointInPolygon(floor_, w) || distanceToPolygonBoundary(floor_, w) <= grow_m + opt_.floor_margin;
      }
      if (risk) risky_[i].push_back(p);
    }
  }
}

std::size_t SettleSearch::voxelCost(const glm::ivec3& c, const SolidVoxel& p) const {
  if (!count_.contains(c)) return floor_.empty() ? 0 : 1;
  std::size_t cost = (p.core && count_.at(c) > 0) + (p.inner && fixed_.at(c));
  if (!outside_.empty()) cost += outside_[static_cast<std::size_t>(c.z - lo_.z) * nx_ + (c.x - lo_.x)];
  return cost;
}

std::size_t SettleSearch::costOf(std::size_t i, const std::vector<SolidVoxel>& pts, const Move& m,
                                 std::size_t stop_at) const {
  std::size_t cost = 0;
  for (const auto& p : pts) {
    cost += voxelCost(mappers_[i](p, m), p);
    if (cost >= stop_at) break;
  }
  return cost;
}

void SettleSearch::place(std::size_t i, int delta) {
  for (const auto& p : points_[i]) {
    if (!p.core) continue;
    const glm::ivec3 c = mappers_[i](p, current_[i]);
    if (count_.contains(c)) count_.at(c) = static_cast<std::uint16_t>(count_.at(c) + delta);
  }
}

std::size_t SettleSearch::fullCost(std::size_t i) {
  place(i, -1);
  const std::size_t c = costOf(i, risky_[i], current_[i], static_cast<std::size_t>(-1));
  place(i, +1);
  return c;
}

float SettleSearch::sizeOf(std::size_t i, const Move& m) const {
  const glm::vec2 t = glm::vec2(m.step) * pitch_ - objects_[i].preferred;
  const float shrink = (3.f - m.scale.x - m.scale.y - m.scale.z) / std::max(1e-6f, opt_.max_shrink);
  const float turn = max_turn_ > 0 ? std::abs(m.yaw) / max_turn_ : 0.f;
  return (opt_.max_move > 0 ? glm::length(t) / opt_.max_move : 0.f) + shrink + turn;
}

bool SettleSearch::supportedAfter(std::size_t i, const Move& m) {
  if (!stands_at_[i]) return true;
  const auto key = std::make_pair(m.step.x, m.step.y);
  auto it = supported_steps_[i].find(key);
  if (it == supported_steps_[i].end()) {
    const Box& b = objects_[i].box;
    const glm::vec2 c(b.position.x + m.step.x * pitch_, b.position.z + m.step.y * pitch_);
    // Firmly: the board is under the centre and a margin beyond it each way (room x and
    // z), so that the centre of mass is not at the board's edge, where it tips over.
    const float margin = std::min(pitch_, 0.5f * std::min(b.size.x, b.size.z));
    bool firm = true;
    for (const glm::vec2 d : {glm::vec2(0.f), glm::vec2(margin, 0.f), glm::vec2(-margin, 0.f), glm::vec2(0.f, margin),
                              glm::vec2(0.f, -margin)}) {
      const auto h = supportHeight(supports_, c + d, b.position.y);
      firm = firm && h && std::abs(*h - *stands_at_[i]) <= pitch_;
    }
    it = supported_steps_[i].emplace(key, firm).first;
  }
  return it->second;
}

// With free_only, a place is free where the object's solid meets no other object's
// and nothing outside the floor, and the structure no more than where it stands (a
// shelf item's solid meets the board it stands on wherever it stands on it) and never
// interior in interior (an item sunk into a panel beyond the contact of two surfaces).
std::size_t SettleSearch::structureCost(std::size_t i, const Move& m) const {
  std::size_t c = 0;
  for (const auto& p : risky_[i]) {
    const glm::ivec3 q = mappers_[i](p, m);
    c += p.inner && count_.contains(q) && fixed_.at(q);
  }
  return c;
}

bool SettleSearch::freeAt(std::size_t i, const Move& m, std::size_t tolerated) const {
  std::size_t structure = 0;
  for (const auto& p : risky_[i]) {
    const glm::ivec3 c = mappers_[i](p, m);
    if (!count_.contains(c)) {
      if (!floor_.empty()) return false;
      continue;
    }
    if ((p.core && count_.at(c) > 0) ||
        (!outside_.empty() && outside_[static_cast<std::size_t>(c.z - lo_.z) * nx_ + (c.x - lo_.x)]))
      return false;
    if (p.interior && fixed_.at(c) == kStructureInterior) return false;  // in a panel, past contact
    structure += p.inner && fixed_.at(c);
    if (structure > tolerated) return false;
  }
  return true;
}

void SettleSearch::jumpRounds() {
  // A round moves one object: of those that collide, the one whose nearest place of fewer
  // collisions is nearest (one that frees it first; of equal ones the smaller object's)
  // goes there: a chair under a table's top goes out from under it, and the table stays.
  for (int round = 0; round < opt_.rounds; ++round) {
    std::size_t who = n_;
    Move to;
    bool to_frees = false;
    for (std::size_t i = 0; i < n_; ++i) {
      if (moves_[i].size() <= 1) continue;
      place(i, -1);
      const std::size_t was = costOf(i, risky_[i], current_[i], static_cast<std::size_t>(-1));
      std::size_t best_cost = was;
      Move best = current_[i];
      const std::size_t tolerated = opt_.free_only ? structureCost(i, current_[i]) : 0;
      if (opt_.free_only && freeAt(i, current_[i], tolerated)) {  // freed where it is (another moved)
        place(i, +1);
        continue;
      }
      for (const Move& m : moves_[i]) {  // smallest first
        if (best_cost == 0) break;
        if (opt_.free_only) {
          if (freeAt(i, m, tolerated) && supportedAfter(i, m)) {
            best_cost = 0;
            best = m;
          }
          continue;
        }
        const std::size_t c = costOf(i, risky_[i], m, best_cost);
        if (c < best_cost && supportedAfter(i, m)) {
          best_cost = c;
          best = m;
        }
      }
      place(i, +1);
      if (best_cost >= was) continue;
      // Of equal moves the smaller object's (fewer solid voxels): a chair gives way to a table.
      const bool frees = best_cost == 0;
      const bool nearer = who == n_ || best.size < to.size - 1e-6f ||
                          (best.size < to.size + 1e-6f && points_[i].size() < points_[who].size());
      if ((frees && !to_frees) || (frees == to_frees && nearer)) {
        who = i;
        to = best;
        to_frees = frees;
      }
    }
    if (who == n_) break;
    place(who, -1);
    current_[who] = to;
    place(who, +1);
  }
}

Move SettleSearch::nextShrink(std::size_t i, std::size_t cost_now) const {
  // A level a round per axis towards the deeper shrink of least cost (the smallest of
  // those): two objects that meet shrink in turn, both giving way. Its aim: the fewest
  // collisions plus shrink_cost per solid voxel given up (of equal totals the least
  // shrink: moves come smallest first).
  auto lostCost = [&](const Move& m) {
    return opt_.shrink_cost * static_cast<float>(points_[i].size()) * (1.f - m.scale.x * m.scale.y * m.scale.z);
  };
  const Move& now = current_[i];
  Move target = now, best = now;
  float target_total = static_cast<float>(cost_now) + lostCost(now);
  for (const Move& m : moves_[i]) {
    if (m.step != now.step || m.yaw != now.yaw || glm::any(glm::lessThan(m.level, now.level))) continue;
    const float room = target_total - lostCost(m);  // the collisions it may leave and still win
    if (room <= 0.f) continue;
    const std::size_t c = costOf(i, risky_[i], m, static_cast<std::size_t>(std::ceil(room)));
    if (static_cast<float>(c) < room) {
      target_total = static_cast<float>(c) + lostCost(m);
      target = m;
    }
  }
  const glm::ivec3 next = now.level + glm::min(target.level - now.level, glm::ivec3(1));
  for (const Move& m : moves_[i])
    if (m.step == now.step && m.yaw == now.yaw && m.level == next) best = m;
  return best;
}

Move SettleSearch::nextStep(std::size_t i, std::size_t cost_now) {
  std::size_t best_cost = cost_now;
  Move best = current_[i];
  for (const Move& m : moves_[i]) {
    if (best_cost == 0 && m.size >= best.size) break;
    // One lattice step a round: two objects that meet both give way, half each.
    if (std::abs(m.step.x - current_[i].step.x) > 1 || std::abs(m.step.y - current_[i].step.y) > 1) continue;
    const std::size_t c = costOf(i, risky_[i], m, best_cost + 1);
    if ((c < best_cost || (c == best_cost && m.size < best.size)) && supportedAfter(i, m)) {
      best_cost = c;
      best = m;
      if (c == 0) break;  // moves come smallest first
    }
  }
  return best;
}

void SettleSearch::stepRounds() {
  for (int round = 0; round < opt_.rounds; ++round) {
    std::vector<std::size_t> cost(n_), order;
    for (std::size_t i = 0; i < n_; ++i) {
      cost[i] = fullCost(i);
      // Those that collide, and those that could come closer to where they would rather be.
      if (cost[i] > 0 || current_[i].size > moves_[i].front().size + 1e-6f) order.push_back(i);
    }
    if (order.empty()) break;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    bool changed = false;
    for (std::size_t i : order) {
      place(i, -1);
      const std::size_t now = costOf(i, risky_[i], current_[i], static_cast<std::size_t>(-1));
      const Move best = opt_.gradual_shrink ? nextShrink(i, now) : nextStep(i, now);
      changed |= best.step != current_[i].step || best.scale != current_[i].scale || best.yaw != current_[i].yaw;
      current_[i] = best;
      place(i, +1);
    }
    if (!changed) break;
  }
}

std::vector<SettleMove> SettleSearch::run() {
  std::vector<SettleMove> out(n_);
  if (n_ == 0 || all_.empty()) return out;
  for (std::size_t i = 0; i < n_; ++i) {
    out[i].cost_before = fullCost(i);
    out[i].voxels = points_[i].size();
  }
  if (opt_.jumps)
    jumpRounds();
  else
    stepRounds();
  for (std::size_t i = 0; i < n_; ++i) {
    out[i].translation = glm::vec3(current_[i].step.x * pitch_, 0.f, current_[i].step.y * pitch_);
    out[i].scale = current_[i].scale;
    out[i].yaw = current_[i].yaw;
    out[i].cost_after = fullCost(i);
  }
  return out;
}

}  // namespace voxscene
