// Designer rules for rooms: floor plans, then per room type its core furniture and what
// goes against the walls, around tables and beside beds. Every candidate goes through
// Placer::place (placer.h): room furniture may stand flush against walls and other
// furniture, as people place it.
#include <algorithm>
#include <cmath>
#include <map>

#include "synth/placer.h"

namespace voxscene::synth {
namespace {

// --- floor plans -------------------------------------------------------------------

// A w x d rectangle or, with l_shape_prob, an L (a corner cut away), turned by a random
// quarter, its bounding box centred on the origin.
Polygon2 makeFloor(Rng& rng, double w, double d, double l_shape_prob) {
  Polygon2 p;
  if (chance(rng, l_shape_prob)) {
    const double a = w * uniformIn(rng, 0.3, 0.5), b = d * uniformIn(rng, 0.3, 0.5);
    p = {{0, 0}, {w, 0}, {w, d - b}, {w - a, d - b}, {w - a, d}, {0, d}};
  } else {
    p = {{0, 0}, {w, 0}, {w, d}, {0, d}};
  }
  const int k = uniformIntMod(rng, 0, 3);
  for (auto& v : p) v = rotateQuarter(k, v - glm::vec2(w / 2, d / 2));
  return normalisePolygon(p);
}

float roomHeight(Rng& rng, float s) {
  // (n + 1/2) voxels, so a ceiling lamp's top voxel is the top layer of the room grid.
  const double h = uniformIn(rng, 2.6, 3.0);
  return static_cast<float>((std::round(h / s - 0.5) + 0.5) * s);
}

// --- furniture groups --------------------------------------------------------------

// A chair facing the opposite of `out`, its front at `edge` (a table's or desk's edge)
// and pushed under it as far as the meshes allow, as people leave dining and desk
// chairs: from a random 15–40 % of its depth under the edge out to 4 cm clear of it.
int tuckedChair(Placer& p, const ModelEntry& chair, int ck, glm::vec2 edge, glm::vec2 out) {
  const float hz = chair.half().z;
  for (float tuck = static_cast<float>(uniformIn(p.rng(), 0.3, 0.8)) * hz; tuck >= -0.041f; tuck -= 0.02f) {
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
  if (lamp) p.placeFromCeiling(*lamp, uniformIntMod(p.rng(), 0, 3), where);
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
  return {static_cast<float>(uniformIn(p.rng(), -spread, spread)), static_cast<float>(uniformIn(p.rng(), -spread, spread))};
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
    libstdcxx::shuffle(classes.begin(), classes.end(), rng);
    for (const auto& cls : classes)
      if (const ModelEntry* m = pool.pick(cls, rng, test)) return m;
    return nullptr;
  };
  if (room_type == "bedroom") {
    const double r = uniformIn(rng, 0, 1);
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
  glm::dvec2 sides(along + uniformIn(rng, slack_lo, slack_hi), across + uniformIn(rng, slack_lo, slack_hi));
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
    const int wi = uniformIntMod(p.rng(), 0, static_cast<int>(p.walls().size()) - 1);
    const Wall& w = p.walls()[wi];
    if (w.len < (i < 12 ? want : 2 * bed->half().x + 0.1f)) continue;
    const float margin = (w.len - 2 * bed->half().x) / 2 - 0.05f;
    t = w.len / 2 + static_cast<float>(uniformIn(p.rng(), -0.6, 0.6)) * std::max(0.f, margin);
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
      if (diningSet(p, "dining_table", "dining_chair", roomCentre(p, 1.5), uniformIntMod(p.rng(), 0, 1), max_objects) >= 0)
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
    ti = diningSet(p, "dining_table", "dining_chair", roomCentre(p, i < 5 ? 0.4 : 1.2), uniformIntMod(p.rng(), 0, 1),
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

}  // namespace voxscene::synth
