// The placer of the designer rules (layout.cpp: rooms, shelf_layout.cpp: shelves): walls
// of a floor, and Placer, which snaps a candidate to the lattice and accepts it only when
// it is free (room furniture in the contact world, shelf items in the voxel world).
#pragma once

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/gtc/matrix_transform.hpp>

#include "synth/synth_detail.h"

namespace voxscene::synth {

// Target gaps, metres, before snapping to the contact lattice (±half its 1 cm pitch):
// a back to its wall (0.5–1.5 cm), and furniture flush with furniture (0–1 cm).
constexpr float kWallGap = 0.01f;
constexpr float kSideGap = 0.005f;
// Box overlap the contact world lets pass without looking at the meshes, metres.
constexpr float kContactTolerance = 0.005f;

inline int kFromDir(glm::vec2 d) {
  if (std::abs(d.x) > std::abs(d.y)) return d.x > 0 ? 1 : 3;
  return d.y > 0 ? 0 : 2;
}
inline glm::vec2 frontOf(int k) { return rotateQuarter(k, {0.f, 1.f}); }
inline glm::vec2 rightOf(int k) { return rotateQuarter(k, {1.f, 0.f}); }
inline glm::vec2 xz(const glm::vec3& v) { return {v.x, v.z}; }

struct Wall {
  glm::vec2 a, u, n;  // start, unit direction, inward normal
  float len = 0;
  int k = 0;  // quarter turn that makes an object's front face n
};

inline std::vector<Wall> wallsOf(const Polygon2& floor) {
  std::vector<Wall> out;
  for (std::size_t i = 0; i < floor.size(); ++i) {
    Wall w;
    w.a = floor[i];
    const glm::vec2 d = floor[(i + 1) % floor.size()] - w.a;
    w.len = glm::length(d);
    if (w.len < 1e-4f) continue;
    w.u = d / w.len;
    w.n = glm::vec2(-w.u.y, w.u.x);
    if (!pointInPolygon(floor, w.a + 0.5f * d + 0.02f * w.n)) w.n = -w.n;
    w.k = kFromDir(w.n);
    out.push_back(w);
  }
  return out;
}

// Cases that line up along a wall, flush side by side when several share one.
inline bool isCase(const std::string& cls) {
  return cls == "wardrobe" || cls == "cabinet" || cls == "bookshelf" || cls == "shelf" || cls == "children_cabinet" ||
         cls == "wine_cabinet";
}

class Placer {
 public:
  // Room furniture: checked in `contact`; shelf items: in `world`.
  Placer(const LayoutContext& ctx, Plan& plan, Rng& rng, ContactWorld& contact)
      : ctx_(ctx), plan_(plan), rng_(rng), contact_(&contact), walls_(wallsOf(plan.floor)) {}
  Placer(const LayoutContext& ctx, Plan& plan, Rng& rng, VoxelWorld& world)
      : ctx_(ctx), plan_(plan), rng_(rng), world_(&world), walls_(wallsOf(plan.floor)) {}

  const std::vector<Wall>& walls() const { return walls_; }
  bool test() const { return plan_.split == "test"; }
  int count() const { return static_cast<int>(plan_.objects.size()); }
  Rng& rng() { return rng_; }

  const ModelEntry* pick(const std::string& cls) { return ctx_.pool.pick(cls, rng_, test()); }
  template <class F>
  const ModelEntry* pick(const std::string& cls, F f) {
    return ctx_.pool.pick(cls, rng_, test(), f);
  }
  // First class of `classes` (in a shuffled order) that has a model.
  const ModelEntry* pickAny(std::vector<std::string> classes) {
    libstdcxx::shuffle(classes.begin(), classes.end(), rng_);
    for (const auto& c : classes)
      if (const ModelEntry* m = pick(c)) return m;
    return nullptr;
  }

  // Places `m` turned by k with its box centred at `centre` (x, z), pos.y = `pos_y`.
  // Returns the placement's index, or -1.
  int place(const ModelEntry& m, int k, glm::vec2 centre, float pos_y, int contact_y = -1, float support = -1.f) {
    if (contact_) return placeInContact(m, k, centre, pos_y);
    const float s = ctx_.voxel_size;
    const glm::vec2 c_raw(m.bounds.centre().x, m.bounds.centre().z);
    const glm::vec2 p = centre - rotateQuarter(k, c_raw);
    const int i = static_cast<int>(std::lround(p.x / s)), kz = static_cast<int>(std::lround(p.y / s));
    int j;
    std::int64_t res;
    splitHeight(pos_y, s, j, res);
    ++plan_.candidates;
    // The cheap box test first: a box poking out of the floor or through the ceiling
    // is refused before its voxels are fetched (or computed, for a new model or turn).
    const Box box = placementBox(m.bounds, k, glm::vec3(i * s, pos_y, kz * s), m.cls);
    if (box.position.y + box.size.y > plan_.height + 1e-3f) {
      ++plan_.rejected;
      return -1;
    }
    for (const auto& c : box.corners())
      if (!pointInPolygon(plan_.floor, {c.x, c.z})) {
        ++plan_.rejected;
        return -1;
      }
    const auto occ = ctx_.cache.get(m.id, k, res);
    const glm::ivec3 shift(i, j, kz);
    if (!world_->fits(*occ, shift, contact_y)) {
      ++plan_.rejected;
      return -1;
    }
    Placement pl =
        placementOf(m, k, glm::vec3(i * s, static_cast<float>(j * static_cast<double>(s) + res * 1e-5), kz * s));
    pl.support_y = support;
    world_->add(*occ, shift, count() + 1);
    plan_.objects.push_back(pl);
    return count() - 1;
  }
  // Room furniture: on the contact lattice, the box inside the floor and below the
  // ceiling (exact), then the contact world.
  int placeInContact(const ModelEntry& m, int k, glm::vec2 centre, float pos_y) {
    const float f = contact_->pitch();
    const glm::vec2 c_raw(m.bounds.centre().x, m.bounds.centre().z);
    const glm::vec2 p = centre - rotateQuarter(k, c_raw);
    ContactWorld::Item item;
    item.model = &m;
    item.k = k;
    int j;
    splitHeight(pos_y, f, j, item.residue_q);
    item.shift = glm::ivec3(static_cast<int>(std::lround(p.x / f)), j, static_cast<int>(std::lround(p.y / f)));
    const glm::vec3 pos(item.shift.x * f, static_cast<float>(j * static_cast<double>(f) + item.residue_q * 1e-5),
                        item.shift.z * f);
    ++plan_.candidates;
    const Box box = placementBox(m.bounds, k, pos, m.cls);
    for (const auto& c : box.corners()) item.box.add(c);
    if (item.box.hi.y > plan_.height + 1e-3f || !footprintInFloor(plan_.floor, item.box) || !contact_->fits(item)) {
      ++plan_.rejected;
      return -1;
    }
    contact_->add(item);
    plan_.objects.push_back(placementOf(m, k, pos));
    return count() - 1;
  }
  int placeOnFloor(const ModelEntry& m, int k, glm::vec2 centre) { return place(m, k, centre, -m.bounds.lo.y); }
  int placeFromCeiling(const ModelEntry& m, int k, glm::vec2 centre) {
    return place(m, k, centre, plan_.height - m.bounds.hi.y);
  }
  // Back against wall `w` (one of walls()) at distance t along it (t = the box centre's
  // coordinate).
  int atWall(const ModelEntry& m, const Wall& w, float t) {
    const glm::vec3 h = m.half();
    if (t < h.x || t > w.len - h.x) return -1;
    const int idx = placeOnFloor(m, w.k, w.a + w.u * t + w.n * (kWallGap + h.z));
    if (idx >= 0) at_wall_.push_back({static_cast<int>(&w - walls_.data()), t, h.x, idx});
    return idx;
  }
  // Up to `tries` random walls and positions; returns the index or -1. A case first
  // tries to stand flush beside a case already at a wall, as rows of wardrobes do.
  int anyWall(const ModelEntry& m, int tries = 12, int* wall_out = nullptr, float* t_out = nullptr) {
    const glm::vec3 h = m.half();
    if (isCase(m.cls) && chance(rng_, 0.75)) {
      std::vector<WallSlot> rows;
      for (const auto& a : at_wall_)
        if (isCase(at(a.index).cls)) rows.push_back(a);
      libstdcxx::shuffle(rows.begin(), rows.end(), rng_);
      for (const auto& a : rows)
        for (float side : {1.f, -1.f}) {
          const float t = a.t + side * (a.half_x + kSideGap + h.x);
          const int idx = atWall(m, walls_[static_cast<std::size_t>(a.wall)], t);
          if (idx >= 0) {
            if (wall_out) *wall_out = a.wall;
            if (t_out) *t_out = t;
            return idx;
          }
        }
    }
    for (int i = 0; i < tries; ++i) {
      const int wi = uniformIntMod(rng_, 0, static_cast<int>(walls_.size()) - 1);
      const Wall& w = walls_[wi];
      if (w.len < 2 * h.x + 0.1f) continue;
      // Corners are popular: a third of the tries hug one end of the wall.
      float t;
      const double r = uniformIn(rng_, 0, 1);
      if (r < 0.17) t = h.x + kWallGap;
      else if (r < 0.33) t = w.len - h.x - kWallGap;
      else t = static_cast<float>(uniformIn(rng_, h.x + 0.05, w.len - h.x - 0.05));
      const int idx = atWall(m, w, t);
      if (idx >= 0) {
        if (wall_out) *wall_out = wi;
        if (t_out) *t_out = t;
        return idx;
      }
    }
    return -1;
  }
  const Placement& at(int i) const { return plan_.objects[static_cast<std::size_t>(i)]; }
  float height() const { return plan_.height; }

 private:
  // The placed object: model `m` turned by k quarters with its origin at `pos`.
  static Placement placementOf(const ModelEntry& m, int k, const glm::vec3& pos) {
    Placement pl;
    pl.model = &m;
    pl.model_id = m.id;
    pl.cls = m.cls;
    pl.k = k;
    pl.pos = pos;
    pl.box = placementBox(m.bounds, k, pos, m.cls);
    return pl;
  }

  struct WallSlot {
    int wall = 0;
    float t = 0, half_x = 0;
    int index = 0;  // the placement
  };
  const LayoutContext& ctx_;
  Plan& plan_;
  Rng& rng_;
  ContactWorld* contact_ = nullptr;
  VoxelWorld* world_ = nullptr;
  std::vector<Wall> walls_;
  std::vector<WallSlot> at_wall_;  // what stands with its back to a wall
};

}  // namespace voxscene::synth
