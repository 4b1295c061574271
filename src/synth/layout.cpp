// Designer rules for rooms and shelves. Every candidate goes through Placer::place,
// which snaps it to a lattice and accepts it only when it is free: room furniture in
// the contact world (it may stand flush against walls and other furniture, as people
// place it), shelf items in the voxel world.
#include <algorithm>
#include <cmath>
#include <map>

#include <glm/gtc/matrix_transform.hpp>

#include "synth/synth_detail.h"

namespace voxscene::synth {
namespace {

// Target gaps, metres, before snapping to the contact lattice (±half its 1 cm pitch):
// a back to its wall (0.5–1.5 cm), and furniture flush with furniture (0–1 cm).
constexpr float kWallGap = 0.01f;
constexpr float kSideGap = 0.005f;
// Box overlap the contact world lets pass without looking at the meshes, metres.
constexpr float kContactTolerance = 0.005f;

int kFromDir(glm::vec2 d) {
  if (std::abs(d.x) > std::abs(d.y)) return d.x > 0 ? 1 : 3;
  return d.y > 0 ? 0 : 2;
}
glm::vec2 frontOf(int k) { return rotateQuarter(k, {0.f, 1.f}); }
glm::vec2 rightOf(int k) { return rotateQuarter(k, {1.f, 0.f}); }
glm::vec2 xz(const glm::vec3& v) { return {v.x, v.z}; }

struct Wall {
  glm::vec2 a, u, n;  // start, unit direction, inward normal
  float len = 0;
  int k = 0;  // quarter turn that makes an object's front face n
};

std::vector<Wall> wallsOf(const Polygon2& floor) {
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
bool isCase(const std::string& cls) {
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
    std::shuffle(classes.begin(), classes.end(), rng_);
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
    Placement pl;
    pl.model = &m;
    pl.model_id = m.id;
    pl.cls = m.cls;
    pl.k = k;
    pl.pos = glm::vec3(i * s, static_cast<float>(j * static_cast<double>(s) + res * 1e-5), kz * s);
    pl.box = placementBox(m.bounds, k, pl.pos, m.cls);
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
    Placement pl;
    pl.model = &m;
    pl.model_id = m.id;
    pl.cls = m.cls;
    pl.k = k;
    pl.pos = pos;
    pl.box = box;
    contact_->add(item);
    plan_.objects.push_back(pl);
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
      std::shuffle(rows.begin(), rows.end(), rng_);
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
      const int wi = uniformInt(rng_, 0, static_cast<int>(walls_.size()) - 1);
      const Wall& w = walls_[wi];
      if (w.len < 2 * h.x + 0.1f) continue;
      // Corners are popular: a third of the tries hug one end of the wall.
      float t;
      const double r = uniform(rng_, 0, 1);
      if (r < 0.17) t = h.x + kWallGap;
      else if (r < 0.33) t = w.len - h.x - kWallGap;
      else t = static_cast<float>(uniform(rng_, h.x + 0.05, w.len - h.x - 0.05));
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

// --- floor plans -------------------------------------------------------------------

// A w x d rectangle or, with l_shape_prob, an L (a corner cut away), turned by a random
// quarter, its bounding box centred on the origin.
Polygon2 makeFloor(Rng& rng, double w, double d, double l_shape_prob) {
  Polygon2 p;
  if (chance(rng, l_shape_prob)) {
    const double a = w * uniform(rng, 0.3, 0.5), b = d * uniform(rng, 0.3, 0.5);
    p = {{0, 0}, {w, 0}, {w, d - b}, {w - a, d - b}, {w - a, d}, {0, d}};
  } else {
    p = {{0, 0}, {w, 0}, {w, d}, {0, d}};
  }
  const int k = uniformInt(rng, 0, 3);
  for (auto& v : p) v = rotateQuarter(k, v - glm::vec2(w / 2, d / 2));
  return normalisePolygon(p);
}

float roomHeight(Rng& rng, float s) {
  // (n + 1/2) voxels, so a ceiling lamp's top voxel is the top layer of the room grid.
  const double h = uniform(rng, 2.6, 3.0);
  return static_cast<float>((std::round(h / s - 0.5) + 0.5) * s);
}

// --- furniture groups --------------------------------------------------------------

// A chair facing the opposite of `out`, its front at `edge` (a table's or desk's edge)
// and pushed under it as far as the meshes allow, as people leave dining and desk
// chairs: from a random 15–40 % of its depth under the edge out to 4 cm clear of it.
int tuckedChair(Placer& p, const ModelEntry& chair, int ck, glm::vec2 edge, glm::vec2 out) {
  const float hz = chair.half().z;
  for (float tuck = static_cast<float>(uniform(p.rng(), 0.3, 0.8)) * hz; tuck >= -0.041f; tuck -= 0.02f) {
    const int idx = p.placeOnFloor(chair, ck, edge + out * (hz - tuck));
    if (idx >= 0) return idx;
  }
  return -1;
}

// A table with chairs around it, all facing it; returns the table's index or -1. The
// models are picked here unless given.
int diningSet(Placer& p, const std::string& table_cls, const std::string& chair_cls, glm::vec2 centre, int k,
              int max_objects, const ModelEntry* table = nullptr, const ModelEntry* chair = nullptr) {
  if (!table) table = p.pick(table_cls);
  if (!table) return -1;
  const int ti = p.placeOnFloor(*table, k, centre);
  if (ti < 0) return -1;
  if (!chair) chair = p.pick(chair_cls);
  if (!chair) return ti;
  const glm::vec3 th = table->half(), ch = chair->half();  // ch.x: the seats' spacing
  const glm::vec2 c = xz(p.at(ti).box.position);
  struct Seat {
    glm::vec2 local;  // chair centre in the table's frame (before the chair's own depth)
    glm::vec2 out;    // outward direction in the table's frame
  };
  std::vector<Seat> seats;
  const int per_side = std::clamp(static_cast<int>(2 * th.x / (2 * ch.x + 0.12f)), 1, 3);
  for (int side : {1, -1})
    for (int i = 0; i < per_side; ++i)
      seats.push_back({{-th.x + (i + 0.5f) * 2 * th.x / per_side, side * th.z}, {0.f, float(side)}});
  if (chance(p.rng(), 0.5))
    for (int side : {1, -1}) seats.push_back({{side * th.x, 0.f}, {float(side), 0.f}});
  for (const auto& seat : seats) {
    if (p.count() >= max_objects) break;
    const glm::vec2 out = rotateQuarter(k, seat.out);
    tuckedChair(p, *chair, kFromDir(-out), c + rotateQuarter(k, seat.local), out);  // facing the table
  }
  return ti;
}

// A desk against a wall with a chair in front of it.
void deskSet(Placer& p, const std::string& chair_cls, int max_objects) {
  const ModelEntry* desk = p.pick("desk");
  if (!desk) return;
  const int di = p.anyWall(*desk);
  if (di < 0 || p.count() >= max_objects) return;
  const ModelEntry* chair = p.pick(chair_cls);
  if (!chair) return;
  const Placement& d = p.at(di);
  const glm::vec2 f = frontOf(d.k);
  tuckedChair(p, *chair, (d.k + 2) % 4, xz(d.box.position) + f * desk->half().z, f);
}

void lampAbove(Placer& p, glm::vec2 where, int max_objects) {
  if (p.count() >= max_objects) return;
  const ModelEntry* lamp = p.pickAny({"pendant_lamp", "ceiling_lamp"});
  if (lamp) p.placeFromCeiling(*lamp, uniformInt(p.rng(), 0, 3), where);
}

void againstWalls(Placer& p, const std::vector<std::pair<std::string, double>>& items, int max_objects) {
  for (const auto& [cls, prob] : items) {
    if (p.count() >= max_objects) return;
    if (!chance(p.rng(), prob)) continue;
    if (const ModelEntry* m = p.pick(cls)) p.anyWall(*m);
  }
}

// A sofa against a wall, a coffee table in front, a TV stand on the opposite wall,
// armchairs at the table's sides. Returns the coffee table's index (or the sofa's).
int sofaSet(Placer& p, const std::vector<std::string>& sofa_classes, const std::string& armchair_cls,
            const std::string& side_table_cls, int max_objects, const ModelEntry* sofa = nullptr) {
  if (!sofa) sofa = p.pickAny(sofa_classes);
  if (!sofa) return -1;
  int wall = -1;
  float t = 0;
  const int si = p.anyWall(*sofa, 16, &wall, &t);
  if (si < 0) return -1;
  const Placement s = p.at(si);
  const glm::vec2 f = frontOf(s.k), r = rightOf(s.k);
  int focus = si;
  // Side tables at the sofa's ends.
  if (const ModelEntry* st = p.pick(side_table_cls))
    for (float side : {1.f, -1.f})
      if (p.count() < max_objects && chance(p.rng(), 0.35))
        for (float gap : {kSideGap, 0.05f})
          if (p.atWall(*st, p.walls()[wall], t + side * (sofa->half().x + gap + st->half().x)) >= 0) break;
  // Coffee table in front.
  if (const ModelEntry* ct = p.pick("coffee_table"); ct && p.count() < max_objects && chance(p.rng(), 0.85)) {
    for (float gap : {0.4f, 0.3f, 0.5f}) {
      const glm::vec2 at = xz(s.box.position) + f * (sofa->half().z + gap + ct->half().z);
      const int ci = p.placeOnFloor(*ct, s.k, at);
      if (ci >= 0) {
        focus = ci;
        break;
      }
    }
  }
  // TV stand on the opposite wall, facing the sofa.
  if (const ModelEntry* tv = p.pick("tv_stand"); tv && p.count() < max_objects && chance(p.rng(), 0.75)) {
    for (const Wall& w : p.walls()) {
      if (glm::dot(w.n, f) > -0.99f) continue;
      const float tt = glm::dot(xz(s.box.position) - w.a, w.u);
      if (p.atWall(*tv, w, tt) >= 0) break;
    }
  }
  // Armchairs beside the coffee table, facing it.
  if (const ModelEntry* ac = p.pick(armchair_cls); ac && focus != si) {
    const Placement c = p.at(focus);
    for (float side : {1.f, -1.f}) {
      if (p.count() >= max_objects || !chance(p.rng(), 0.45)) continue;
      const glm::vec2 out = r * side;
      const float half_x = c.k % 2 == s.k % 2 ? p.at(focus).model->half().x : p.at(focus).model->half().z;
      const glm::vec2 at = xz(c.box.position) + out * (half_x + 0.35f + ac->half().z);
      p.placeOnFloor(*ac, kFromDir(-out), at);
    }
  }
  return focus;
}

glm::vec2 roomCentre(Placer& p, double spread) {
  return {static_cast<float>(uniform(p.rng(), -spread, spread)), static_cast<float>(uniform(p.rng(), -spread, spread))};
}

// The models a room is built around, picked before its floor is drawn so that the floor
// can be tight for them.
struct Core {
  const ModelEntry* bed = nullptr;       // bedrooms
  const ModelEntry* nightstand = nullptr;
  const ModelEntry* sofa = nullptr;      // living rooms
  const ModelEntry* table = nullptr;     // dining rooms
  const ModelEntry* chair = nullptr;
};

const std::vector<std::string> kLivingSofas = {"multi_seat_sofa", "multi_seat_sofa", "loveseat_sofa", "l_shaped_sofa",
                                               "lazy_sofa"};

Core pickCore(const ModelPool& pool, Rng& rng, bool test, const std::string& room_type) {
  Core c;
  auto any = [&](std::vector<std::string> classes) -> const ModelEntry* {
    std::shuffle(classes.begin(), classes.end(), rng);
    for (const auto& cls : classes)
      if (const ModelEntry* m = pool.pick(cls, rng, test)) return m;
    return nullptr;
  };
  if (room_type == "bedroom") {
    const double r = uniform(rng, 0, 1);
    c.bed = pool.pick(r < 0.6 ? "double_bed" : (r < 0.8 ? "single_bed" : "kids_bed"), rng, test);
    if (!c.bed) c.bed = any({"double_bed", "single_bed", "kids_bed"});
    c.nightstand = pool.pick("nightstand", rng, test);
  } else if (room_type == "livingroom") {
    c.sofa = any(kLivingSofas);
  } else {
    c.table = pool.pick("dining_table", rng, test);
    c.chair = pool.pick("dining_chair", rng, test);
  }
  return c;
}

// Floor sides tight for the core, as in real rooms: what its group needs along and
// across (the bed with its nightstands and a passage at its foot; the sofa, coffee table,
// TV stand and passages; the table with chairs pulled out all round) plus a little
// slack, within the room type's range; the long need on a random side.
glm::dvec2 floorSides(Rng& rng, const std::string& room_type, const Core& c) {
  double along, across, slack_lo, slack_hi, lo, hi;
  if (room_type == "bedroom") {
    const glm::vec3 b = c.bed ? 2.f * c.bed->half() : glm::vec3(1.6f, 0.5f, 2.f);
    along = b.x + (c.nightstand ? 4 * c.nightstand->half().x + 0.1 : 0.0) + 0.6;
    across = b.z + 0.9;
    slack_lo = 0.0, slack_hi = 1.2, lo = 3.0, hi = 5.8;
  } else if (room_type == "livingroom") {
    const glm::vec3 s = c.sofa ? 2.f * c.sofa->half() : glm::vec3(2.f, 0.8f, 0.9f);
    along = s.x + 1.0;
    across = s.z + 2.45;  // gap, coffee table, gap, TV stand, passage
    slack_lo = 0.3, slack_hi = 2.0, lo = 3.5, hi = 8.0;
  } else {
    const glm::vec3 t = c.table ? 2.f * c.table->half() : glm::vec3(1.6f, 0.75f, 0.9f);
    const double ring = 2 * ((c.chair ? 2 * c.chair->half().z : 0.5) + 0.45);
    along = t.x + ring;
    across = t.z + ring;
    slack_lo = 0.2, slack_hi = 1.5, lo = 3.5, hi = 8.0;
  }
  glm::dvec2 sides(along + uniform(rng, slack_lo, slack_hi), across + uniform(rng, slack_lo, slack_hi));
  if (chance(rng, 0.5)) std::swap(sides.x, sides.y);
  return glm::clamp(sides, glm::dvec2(lo), glm::dvec2(hi));
}

bool layoutBedroom(Placer& p, int max_objects, const Core& core) {
  // The bed: headboard against a wall, preferring walls with room for nightstands.
  const ModelEntry* bed = core.bed;
  if (!bed) return false;
  const ModelEntry* ns = core.nightstand;
  const float want = 2 * bed->half().x + (ns ? 4 * ns->half().x + 0.3f : 0.4f);
  int bi = -1, wall = -1;
  float t = 0;
  for (int i = 0; i < 24 && bi < 0; ++i) {
    const int wi = uniformInt(p.rng(), 0, static_cast<int>(p.walls().size()) - 1);
    const Wall& w = p.walls()[wi];
    if (w.len < (i < 12 ? want : 2 * bed->half().x + 0.1f)) continue;
    const float margin = (w.len - 2 * bed->half().x) / 2 - 0.05f;
    t = w.len / 2 + static_cast<float>(uniform(p.rng(), -0.6, 0.6)) * std::max(0.f, margin);
    bi = p.atWall(*bed, w, t);
    wall = wi;
  }
  if (bi < 0) return false;
  // Nightstands beside it, on the same wall, one model for both.
  if (ns)
    for (float side : {-1.f, 1.f})
      if (chance(p.rng(), 0.8))
        for (float gap : {kSideGap, 0.02f, 0.05f, 0.12f})
          if (p.atWall(*ns, p.walls()[wall], t + side * (bed->half().x + gap + ns->half().x)) >= 0) break;
  const Placement b = p.at(bi);
  // A bench or stool at the foot of the bed.
  if (chance(p.rng(), 0.15))
    if (const ModelEntry* st = p.pick("stool"))
      p.placeOnFloor(*st, b.k, xz(b.box.position) + frontOf(b.k) * (bed->half().z + 0.12f + st->half().z));
  // Lamp above the bed.
  const bool lamp_bed = chance(p.rng(), 0.5);
  if (lamp_bed) lampAbove(p, xz(b.box.position), max_objects);
  againstWalls(p, {{"wardrobe", 0.75}, {"wardrobe", 0.15}}, max_objects);
  if (chance(p.rng(), 0.45)) deskSet(p, "chair", max_objects);
  if (chance(p.rng(), 0.25) && p.count() < max_objects) {
    if (const ModelEntry* dt = p.pick("dressing_table")) {
      const int di = p.anyWall(*dt);
      if (di >= 0 && p.count() < max_objects)
        if (const ModelEntry* st = p.pickAny({"dressing_chair", "stool"})) {
          const Placement d = p.at(di);
          tuckedChair(p, *st, (d.k + 2) % 4, xz(d.box.position) + frontOf(d.k) * dt->half().z, frontOf(d.k));
        }
    }
  }
  // TV stand facing the bed.
  if (chance(p.rng(), 0.3))
    if (const ModelEntry* tv = p.pick("tv_stand"))
      for (const Wall& w : p.walls()) {
        if (glm::dot(w.n, frontOf(b.k)) > -0.99f) continue;
        if (p.atWall(*tv, w, glm::dot(xz(b.box.position) - w.a, w.u)) >= 0) break;
      }
  againstWalls(p, {{"bookshelf", 0.3}, {"shelf", 0.25}, {"cabinet", 0.3}, {"children_cabinet", 0.15},
                   {"armchair", 0.2}, {"table", 0.15}, {"sofa", 0.1}},
               max_objects);
  if (!lamp_bed && chance(p.rng(), 0.5)) lampAbove(p, roomCentre(p, 0.3), max_objects);
  // Fill up to the minimum of three.
  for (int i = 0; i < 6 && p.count() < 3; ++i)
    againstWalls(p, {{"cabinet", 1.0}, {"wardrobe", 1.0}, {"shelf", 1.0}, {"armchair", 1.0}}, 3);
  return p.count() >= 3;
}

bool layoutLiving(Placer& p, int max_objects, const Core& core) {
  const int focus = sofaSet(p, kLivingSofas, chance(p.rng(), 0.5) ? "armchair" : "lounge_chair", "corner_side_table",
                            max_objects, core.sofa);
  if (focus < 0) return false;
  if (chance(p.rng(), 0.5)) lampAbove(p, xz(p.at(focus).box.position), max_objects);
  // A dining corner in larger rooms.
  if (chance(p.rng(), 0.35)) {
    for (int i = 0; i < 6; ++i)
      if (diningSet(p, "dining_table", "dining_chair", roomCentre(p, 1.5), uniformInt(p.rng(), 0, 1), max_objects) >= 0)
        break;
  }
  againstWalls(p, {{"bookshelf", 0.4}, {"shelf", 0.3}, {"cabinet", 0.35}, {"wine_cabinet", 0.2},
                   {"console_table", 0.2}, {"armchair", 0.2}, {"lounge_chair", 0.15}, {"stool", 0.1},
                   {"corner_side_table", 0.2}},
               max_objects);
  if (chance(p.rng(), 0.2)) deskSet(p, "lounge_chair", max_objects);
  if (chance(p.rng(), 0.4)) lampAbove(p, roomCentre(p, 0.5), max_objects);
  for (int i = 0; i < 6 && p.count() < 3; ++i)
    againstWalls(p, {{"cabinet", 1.0}, {"bookshelf", 1.0}, {"shelf", 1.0}, {"armchair", 1.0}}, 3);
  return p.count() >= 3;
}

bool layoutDining(Placer& p, int max_objects, const Core& core) {
  int ti = -1;
  for (int i = 0; i < 10 && ti < 0; ++i)
    ti = diningSet(p, "dining_table", "dining_chair", roomCentre(p, i < 5 ? 0.4 : 1.2), uniformInt(p.rng(), 0, 1),
                   max_objects, core.table, core.chair);
  if (ti < 0) return false;
  if (chance(p.rng(), 0.8)) lampAbove(p, xz(p.at(ti).box.position), max_objects);
  againstWalls(p, {{"cabinet", 0.5}, {"wine_cabinet", 0.35}, {"console_table", 0.35}, {"bookshelf", 0.25},
                   {"shelf", 0.25}, {"cabinet", 0.2}, {"corner_side_table", 0.2}},
               max_objects);
  if (chance(p.rng(), 0.25))
    sofaSet(p, {"multi_seat_sofa", "loveseat_sofa"}, "armchair", "corner_side_table", max_objects);
  for (int i = 0; i < 6 && p.count() < 3; ++i)
    againstWalls(p, {{"cabinet", 1.0}, {"bookshelf", 1.0}, {"shelf", 1.0}, {"armchair", 1.0}}, 3);
  return p.count() >= 3;
}

}  // namespace

bool layoutRoom(const LayoutContext& ctx, Rng& rng, Plan& plan) {
  plan.objects.clear();
  const bool bedroom = plan.room_type == "bedroom";
  VOX_CHECK(ctx.cores != nullptr);
  const Core core = pickCore(ctx.pool, rng, plan.split == "test", plan.room_type);
  const glm::dvec2 sides = floorSides(rng, plan.room_type, core);
  plan.floor = makeFloor(rng, sides.x, sides.y, bedroom ? 0.3 : 0.35);
  plan.height = roomHeight(rng, ctx.voxel_size);
  ContactWorld world(*ctx.cores, kContactTolerance);
  Placer p(ctx, plan, rng, world);
  const int max_objects = bedroom ? 13 : 21;
  if (bedroom) return layoutBedroom(p, max_objects, core);
  if (plan.room_type == "livingroom") return layoutLiving(p, max_objects, core);
  return layoutDining(p, max_objects, core);
}

// --- shelves -------------------------------------------------------------------------

namespace {

void appendBox(Mesh& m, glm::vec3 lo, glm::vec3 hi) {
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : faces) {
    m.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    m.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
    m.triangle_material.push_back(0);
    m.triangle_material.push_back(0);
  }
}

struct Bay {
  float y = 0;          // board top, metres (room frame)
  float clearance = 0;  // free height above it
  float x0 = 0, x1 = 0, z0 = 0, z1 = 0;  // where items may stand (room frame)
  int contact = -1;     // lattice y up to which the board's voxels may touch an item
};

// The parametric board shelf (canonical frame: centred in x/z, bottom at y = 0, open
// front +Z), every board top on the lattice; its mesh is a list of closed boxes.
std::shared_ptr<Mesh> parametricShelf(Rng& rng, float s, std::vector<Bay>& bays) {
  auto snap = [s](double v) { return static_cast<float>(std::max(1.0, std::round(v / s)) * s); };
  const float W = snap(uniform(rng, 0.6, 1.2)), D = snap(uniform(rng, 0.28, 0.4));
  const float side = s, back = s, board = s;
  const int boards = uniformInt(rng, 2, 5);
  const float x0 = -W / 2, x1 = W / 2, z0 = -D / 2, z1 = D / 2;
  float y = snap(0.06);  // plinth top: the lowest board
  for (int i = 0; i < boards; ++i) {
    const float clearance = snap(uniform(rng, 0.24, 0.38));
    Bay b;
    b.y = y;
    b.clearance = clearance;
    b.x0 = x0 + side + s;
    b.x1 = x1 - side - s;
    b.z0 = z0 + back + s;
    b.z1 = z1 - s;
    b.contact = static_cast<int>(std::lround(y / s));
    bays.push_back(b);
    y += clearance + board;
  }
  const float H = y;  // the top board's top
  auto mesh = std::make_shared<Mesh>();
  mesh->materials.push_back({"wood", glm::vec3(0.62f, 0.46f, 0.3f), 1.f});
  appendBox(*mesh, {x0, 0, z0}, {x0 + side, H, z1});                        // left side
  appendBox(*mesh, {x1 - side, 0, z0}, {x1, H, z1});                        // right side
  appendBox(*mesh, {x0 + side, 0, z0}, {x1 - side, H, z0 + back});          // back
  appendBox(*mesh, {x0 + side, 0, z0 + back}, {x1 - side, bays[0].y, z1});  // plinth
  for (const auto& b : bays)
    appendBox(*mesh, {x0 + side, b.y + b.clearance, z0 + back}, {x1 - side, b.y + b.clearance + board, z1});
  return mesh;
}

// The open compartments of a catalog shelf placed in the room frame, found in its
// voxels: columns where solid voxels end and at least 0.12 m of free space follows
// below more solid (enclosed cavities are solid after hole filling, so closed
// cabinets have none). The board top itself comes from the mesh's upward faces.
std::vector<Bay> catalogBays(const Mesh& placed, const OccupancyGrid& occ, glm::ivec3 shift, float s) {
  std::map<int, std::vector<std::pair<glm::ivec2, int>>> supports;  // top layer -> (column, free run)
  for (int z = 0; z < occ.dims.z; ++z)
    for (int x = 0; x < occ.dims.x; ++x)
      for (int y = 0; y + 1 < occ.dims.y; ++y) {
        if (!occ.data[occ.offset(x, y, z)] || occ.data[occ.offset(x, y + 1, z)]) continue;
        int run = 0;
        while (y + 1 + run < occ.dims.y && !occ.data[occ.offset(x, y + 1 + run, z)]) ++run;
        if (y + 1 + run >= occ.dims.y) continue;  // open to the sky: the shelf's top
        if (run * s >= 0.12f) supports[y + 1].push_back({{x, z}, run});
      }
  std::vector<Bay> bays;
  for (const auto& [top, cols] : supports) {
    // Columns per x, and the common z range and clearance.
    std::map<int, std::pair<int, int>> zr;  // x -> (min z, max z)
    std::map<int, int> run_of;
    for (const auto& [c, run] : cols) {
      auto it = zr.find(c.x);
      if (it == zr.end()) zr[c.x] = {c.y, c.y};
      else it->second = {std::min(it->second.first, c.y), std::max(it->second.second, c.y)};
      run_of[c.x] = run_of.count(c.x) ? std::min(run_of[c.x], run) : run;
    }
    // Contiguous x intervals at least 0.12 m deep.
    int start = -1, prev = -10, zlo = 0, zhi = 1 << 30, run = 1 << 30;
    auto flush = [&](int end) {
      if (start < 0) return;
      const float w = (end - start + 1) * s, d = (zhi - zlo + 1) * s;
      if (w >= 0.15f && d >= 0.12f) {
        Bay b;
        const glm::ivec3 lo = occ.lo + shift;
        b.x0 = (lo.x + start + 1) * s;
        b.x1 = (lo.x + end) * s;
        b.z0 = (lo.z + zlo + 1) * s;
        b.z1 = (lo.z + zhi) * s;
        // The exact board top: the highest upward face near the voxel estimate.
        const float est = (lo.y + top) * s;
        float best = -1e9f;
        for (const auto& t : placed.triangles) {
          const glm::vec3 a = placed.vertices[t.x], bb = placed.vertices[t.y], c = placed.vertices[t.z];
          const glm::vec3 n = glm::cross(bb - a, c - a);
          const float len = glm::length(n);
          if (!(len > 1e-12f) || n.y / len < 0.999f) continue;
          const glm::vec3 m = (a + bb + c) / 3.f;
          if (a.y < est - 1.6f * s || a.y > est - 0.2f * s) continue;
          if (m.x < b.x0 - 0.1f || m.x > b.x1 + 0.1f || m.z < b.z0 - 0.1f || m.z > b.z1 + 0.1f) continue;
          best = std::max(best, a.y);
        }
        if (best > -1e8f) {
          b.y = best;
          b.clearance = run * s;
          b.contact = static_cast<int>(std::floor(best / s)) + 1;
          bays.push_back(b);
        }
      }
      start = -1;
      zlo = 0;
      zhi = 1 << 30;
      run = 1 << 30;
    };
    for (const auto& [x, r] : zr) {
      const int depth = r.second - r.first + 1;
      if (depth * s < 0.12f) continue;
      if (x != prev + 1) flush(prev);
      if (start < 0) {
        start = x;
        zlo = r.first;
        zhi = r.second;
      } else {
        zlo = std::max(zlo, r.first);
        zhi = std::min(zhi, r.second);
      }
      run = std::min(run, run_of[x]);
      prev = x;
    }
    flush(prev);
  }
  return bays;
}

}  // namespace

bool layoutShelf(const LayoutContext& ctx, Rng& rng, Plan& plan) {
  plan.objects.clear();
  plan.structure.clear();
  plan.generated.clear();
  const float s = ctx.voxel_size;
  // Half of the scenes take a catalog shelf where the CAD folder has open ones.
  const bool test = plan.split == "test";
  const ModelEntry* catalog = chance(rng, 0.5) ? ctx.pool.pick("largeshelf", rng, test) : nullptr;
  std::vector<Bay> bays;
  std::shared_ptr<const Mesh> placed;
  std::shared_ptr<const OccupancyGrid> shelf_occ;
  glm::ivec3 shift(0);
  Placement st;
  st.cls = "largeshelf";
  if (catalog) {
    // Centred on the room origin, bottom on the floor, snapped to the lattice.
    const glm::vec3 c = catalog->bounds.centre();
    const int i = static_cast<int>(std::lround(-c.x / s)), kz = static_cast<int>(std::lround(-c.z / s));
    int j;
    std::int64_t res;
    splitHeight(-catalog->bounds.lo.y, s, j, res);
    st.model = catalog;
    st.model_id = catalog->id;
    st.pos = glm::vec3(i * s, static_cast<float>(j * static_cast<double>(s) + res * 1e-5), kz * s);
    st.box = placementBox(catalog->bounds, 0, st.pos, "largeshelf");
    shift = glm::ivec3(i, j, kz);
    shelf_occ = ctx.cache.get(catalog->id, 0, res);
    auto m = std::make_shared<Mesh>(*ctx.db.loadMesh(catalog->id));
    m->transform(glm::translate(glm::mat4(1.f), st.pos));
    placed = m;
    bays = catalogBays(*placed, *shelf_occ, shift, s);
    if (bays.empty()) return false;  // a closed cabinet: try again
  } else {
    auto mesh = parametricShelf(rng, s, bays);
    st.model_id = plan.house_id + "-body";
    st.box = placementBox(mesh->bounds(), 0, glm::vec3(0.f), "largeshelf");
    plan.generated.emplace_back(st.model_id, mesh);
    Lattice lat;
    lat.voxel_size = s;
    shelf_occ = std::make_shared<const OccupancyGrid>(voxelizeMesh(*mesh, lat, VoxelizeOptions{}));
    placed = mesh;
  }
  plan.structure.push_back(st);

  // The scene around it: a floor a little larger than the shelf, the ceiling above it.
  const Aabb sb = placed->bounds();
  const float m = 0.1f;
  plan.floor = normalisePolygon({{sb.lo.x - m, sb.lo.z - m}, {sb.hi.x + m, sb.lo.z - m},
                                 {sb.hi.x + m, sb.hi.z + m}, {sb.lo.x - m, sb.hi.z + m}});
  // The floor's bounding box is the room frame's centre: keep it at the origin.
  const glm::vec2 centre(0.5f * (sb.lo.x + sb.hi.x), 0.5f * (sb.lo.z + sb.hi.z));
  if (glm::length(centre) > 1e-4f) {
    const float hw = std::max(std::abs(sb.lo.x), std::abs(sb.hi.x)) + m;
    const float hd = std::max(std::abs(sb.lo.z), std::abs(sb.hi.z)) + m;
    plan.floor = normalisePolygon({{-hw, -hd}, {hw, -hd}, {hw, hd}, {-hw, hd}});
  }
  plan.height = static_cast<float>((std::round((sb.hi.y + 0.1f) / s) + 0.5) * s);
  VoxelWorld world(s, plan.floor, static_cast<int>(std::floor(plan.height / s)));
  world.add(*shelf_occ, shift, -1);

  // Items on the boards, left to right, a theme a board.
  Placer p(ctx, plan, rng, world);
  const std::vector<std::vector<std::string>> themes = {
      {"bookcolumn", "bookcolumn", "bookstack"},
      {"bottle", "jar", "can", "cup", "wineglass", "foodbox", "foodbag"},
      {"bowl", "plate", "pot", "pan", "cup", "jar"},
      {"natureshelftrinkets", "jar", "bowl", "hardware", "bookstack"}};
  const int target = uniformInt(rng, 3, 20);
  std::vector<int> order(bays.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::shuffle(order.begin(), order.end(), rng);
  for (int pass = 0; pass < 2 && p.count() < target; ++pass)
    for (int bi : order) {
      if (p.count() >= target) break;
      const Bay& bay = bays[static_cast<std::size_t>(bi)];
      const auto& theme = themes[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(themes.size()) - 1))];
      float cursor = bay.x0;
      int fails = 0;
      while (p.count() < target && fails < 6) {
        const std::string& cls = theme[static_cast<std::size_t>(uniformInt(rng, 0, static_cast<int>(theme.size()) - 1))];
        const bool book = cls == "bookcolumn" || cls == "bookstack";
        const int k = book ? 0 : uniformInt(rng, 0, 3);
        const ModelEntry* item = p.pick(cls, [&](const ModelEntry& e) {
          const glm::vec3 h = e.half();
          const float hx = k % 2 ? h.z : h.x, hz = k % 2 ? h.x : h.z;
          return 2 * h.y <= bay.clearance - 2 * s && 2 * hz <= bay.z1 - bay.z0 && 2 * hx <= (bay.x1 - bay.x0) / 2;
        });
        if (!item) {
          ++fails;
          continue;
        }
        const glm::vec3 h = item->half();
        const float hx = k % 2 ? h.z : h.x, hz = k % 2 ? h.x : h.z;
        const float x = cursor + static_cast<float>(uniform(rng, 0.0, book ? 0.01 : 0.06)) + hx;
        if (x + hx > bay.x1) break;  // the board is full
        const float z = book ? bay.z0 + hz
                             : static_cast<float>(uniform(rng, bay.z0 + hz, std::max(bay.z0 + hz, bay.z1 - hz)));
        const int idx = p.place(*item, k, {x, z}, bay.y - item->bounds.lo.y, bay.contact, bay.y);
        if (idx >= 0) {
          cursor = x + hx;
        } else {
          cursor += 2 * s;
          ++fails;
        }
      }
    }
  return p.count() >= 3;
}

}  // namespace voxscene::synth
