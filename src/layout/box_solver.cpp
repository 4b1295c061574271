#include "voxscene/layout/box_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "voxscene/error.h"
#include "voxscene/geometry/squaring.h"
#include "voxscene/io/json_io.h"

namespace voxscene {
namespace {

// A footprint in x/z: centre, unit axes (images of +X and +Z), half extents.
struct Footprint {
  glm::dvec2 c, u, v;
  double hx, hz;
};

Footprint footprintOf(const Box& b) {
  const glm::mat3 r = yawMatrix(b.angle);
  return {{b.position.x, b.position.z}, {r[0].x, r[0].z}, {r[2].x, r[2].z}, b.size.x, b.size.z};
}

double radiusAlong(const Footprint& f, const glm::dvec2& n) {
  return f.hx * std::abs(glm::dot(f.u, n)) + f.hz * std::abs(glm::dot(f.v, n));
}

// The least-penetrating axis of two overlapping boxes: depth (metres) and the unit
// direction from a to b (room frame). depth 0 when they overlap by no more than
// `tolerance` along some axis (the y range included).
struct Penetration {
  double depth = 0;
  glm::dvec3 dir{0.0};
};

Penetration penetration(const Box& a, const Box& b, bool with_y, double tolerance) {
  const double oy = std::min<double>(a.position.y + a.size.y, b.position.y + b.size.y) -
                    std::max<double>(a.position.y - a.size.y, b.position.y - b.size.y);
  if (!(oy > tolerance)) return {};
  const Footprint fa = footprintOf(a), fb = footprintOf(b);
  const glm::dvec2 d = fb.c - fa.c;
  Penetration best;
  best.depth = std::numeric_limits<double>::infinity();
  for (const glm::dvec2& n : {fa.u, fa.v, fb.u, fb.v}) {
    const double dn = glm::dot(d, n);
    const double o = radiusAlong(fa, n) + radiusAlong(fb, n) - std::abs(dn);
    if (!(o > tolerance)) return {};
    if (o < best.depth) {
      const double s = dn < 0 ? -1.0 : 1.0;
      best = {o, {s * n.x, 0.0, s * n.y}};
    }
  }
  if (with_y && oy < best.depth) best = {oy, {0.0, b.position.y < a.position.y ? -1.0 : 1.0, 0.0}};
  return best;
}

// The floor as the solver uses it: counter-clockwise, with each edge's inward normal.
struct Floor {
  Polygon2 poly;                   // CCW
  std::vector<glm::dvec2> normal;  // [N] inward unit normal of edge (poly[i], poly[i+1])
  bool empty() const { return poly.size() < 3; }
};

Floor makeFloor(const Polygon2& floor) {
  Floor f;
  if (floor.size() < 3) return f;
  f.poly = normalisePolygon(floor);
  for (std::size_t i = 0, n = f.poly.size(); i < n; ++i) {
    const glm::dvec2 e = glm::dvec2(f.poly[(i + 1) % n]) - glm::dvec2(f.poly[i]);
    const double len = glm::length(e);
    f.normal.push_back(len > 0 ? glm::dvec2(-e.y, e.x) / len : glm::dvec2(0.0));
  }
  return f;
}

std::array<glm::dvec2, 4> cornersOf(const Footprint& f) {
  const glm::dvec2 a = f.hx * f.u, b = f.hz * f.v;
  return {f.c - a - b, f.c + a - b, f.c + a + b, f.c - a + b};
}

// What is most outside: a footprint corner outside the floor (its distance to the
// nearest edge) or a floor edge through the footprint (the least move that clears
// it), and the move of the box (without gap) that undoes it; `gap_dir` is the unit direction the gap is
// added along. `any` is false when the footprint is inside.
struct Violation {
  bool any = false;
  double depth = 0;
  glm::dvec2 move{0.0}, gap_dir{0.0};
};

Violation worstFloorViolation(const Footprint& fp, const Floor& floor, double tolerance) {
  Violation worst;
  const std::size_t n = floor.poly.size();
  for (const glm::dvec2& p : cornersOf(fp)) {
    if (pointInPolygon(floor.poly, glm::vec2(p))) continue;
    // The nearest edge is the violated one.
    double best = std::numeric_limits<double>::infinity();
    std::size_t edge = 0;
    glm::dvec2 closest(0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dvec2 a(floor.poly[i]), b(floor.poly[(i + 1) % n]);
      const glm::dvec2 e = b - a;
      const double ee = glm::dot(e, e);
      const double t = ee > 0 ? std::clamp(glm::dot(p - a, e) / ee, 0.0, 1.0) : 0.0;
      const glm::dvec2 q = a + t * e;
      const double dist = glm::length(p - q);
      if (dist < best) best = dist, edge = i, closest = q;
    }
    if (worst.any && best <= worst.depth) continue;
    const glm::dvec2 nrm = floor.normal[edge];
    const double line = -glm::dot(p - glm::dvec2(floor.poly[edge]), nrm);
    Violation v;
    v.any = true;
    v.depth = best;
    if (line > 0) {
      v.move = line * nrm, v.gap_dir = nrm;
    } else if (best > 0) {
      // Past the end of the nearest edge, on its line's inner side: to the closest point.
      v.gap_dir = (closest - p) / best, v.move = closest - p;
    } else {
      v.gap_dir = nrm;
    }
    worst = v;
  }
  // Floor edges through the footprint's interior (every corner may be inside: the
  // reflex corner of an L pokes in): separating-axis test of the edge against the
  // footprint on the edge's normal and the footprint's two axes; the box moves by the
  // least of: inward past the edge's line, or along a footprint axis past the edge's ends.
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a(floor.poly[i]), b(floor.poly[(i + 1) % n]);
    const glm::dvec2 nrm = floor.normal[i];
    const double t = glm::dot(fp.c - a, nrm), r = radiusAlong(fp, nrm);
    if (!(t - r < -tolerance && t + r > tolerance)) continue;
    Violation v;
    v.any = true;
    v.depth = r - t;
    v.gap_dir = nrm;
    bool separated = false;
    for (int k = 0; k < 2 && !separated; ++k) {
      const glm::dvec2 axis = k == 0 ? fp.u : fp.v;
      const double h = k == 0 ? fp.hx : fp.hz;
      const double pa = glm::dot(a - fp.c, axis), pb = glm::dot(b - fp.c, axis);
      const double s0 = std::min(pa, pb), s1 = std::max(pa, pb);
      if (!(s0 < h - tolerance && s1 > -h + tolerance)) separated = true;
      // Box to the -axis side of the edge (its max at s0), or to the +axis side (its min at s1).
      if (h - s0 < v.depth) v.depth = h - s0, v.gap_dir = -axis;
      if (s1 + h < v.depth) v.depth = s1 + h, v.gap_dir = axis;
    }
    if (separated || (worst.any && v.depth <= worst.depth)) continue;
    v.move = v.depth * v.gap_dir;
    worst = v;
  }
  return worst;
}

// The structure entry that bounds a shelf item: the one containing its centre, else
// the one with the nearest centre. Null when the scene has none.
const Box* boundingStructure(const AnchorScene& scene, const Box& item) {
  const Box* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& st : scene.structure) {
    if (st.box.contains(item.position)) return &st.box;
    const double d = glm::length(glm::dvec3(st.box.position - item.position));
    if (d < best_d) best_d = d, best = &st.box;
  }
  return best;
}

// The item's half extent along the axes of `frame` (its yaw relative to the frame's).
glm::dvec3 extentIn(const Box& item, const Box& frame) {
  const double rel = static_cast<double>(item.angle) - frame.angle;
  const double c = std::abs(std::cos(rel)), s = std::abs(std::sin(rel));
  return {item.size.x * c + item.size.z * s, item.size.y, item.size.x * s + item.size.z * c};
}

double outsideStructure(const Box& item, const Box& st) {
  const glm::dvec3 l(st.toLocal(item.position));
  const glm::dvec3 e = extentIn(item, st);
  double out = 0;
  for (int k = 0; k < 3; ++k) out = std::max(out, std::abs(l[k]) + e[k] - st.size[k]);
  return out;
}

void clampIntoStructure(Box& item, const Box& st, double gap) {
  const glm::dvec3 l0(st.toLocal(item.position));
  const glm::dvec3 e = extentIn(item, st);
  glm::dvec3 l = l0;
  for (int k = 0; k < 3; ++k) {
    const double lim = st.size[k] - gap - e[k];
    l[k] = lim < 0 ? 0.0 : std::clamp(l[k], -lim, lim);
  }
  // Untouched unless clamped (the frame round trip would move it by rounding).
  if (l != l0) item.position = st.toWorld(glm::vec3(l));
}

struct SceneBounds {
  bool shelf = false;
  Floor floor;
};

double outsideBounds(const AnchorScene& scene, const SceneBounds& sb, const Box& b, double tolerance) {
  if (sb.shelf && !scene.structure.empty()) return outsideStructure(b, *boundingStructure(scene, b));
  if (sb.floor.empty()) return 0;
  return worstFloorViolation(footprintOf(b), sb.floor, tolerance).depth;
}

void pullInside(const AnchorScene& scene, const SceneBounds& sb, Box& b, const BoxSolverOptions& opt) {
  if (sb.shelf && !scene.structure.empty()) return clampIntoStructure(b, *boundingStructure(scene, b), opt.gap);
  if (sb.floor.empty()) return;
  for (int step = 0; step < 8; ++step) {
    const Violation v = worstFloorViolation(footprintOf(b), sb.floor, opt.tolerance);
    if (!v.any) return;
    const glm::dvec2 m = v.move + static_cast<double>(opt.gap) * v.gap_dir;
    b.position.x = static_cast<float>(b.position.x + m.x);
    b.position.z = static_cast<float>(b.position.z + m.y);
  }
}

// `b`'s yaw turned to square it with its bounds (the floor's edges; a shelf item with
// its structure box) where that takes at most `within` radians; else its own yaw.
float squaredYaw(const AnchorScene& scene, const SceneBounds& sb, const Box& b, float within) {
  Polygon2 edges = sb.floor.empty() ? Polygon2{} : scene.floor;
  if (sb.shelf && !scene.structure.empty()) {
    const Footprint f = footprintOf(*boundingStructure(scene, b));
    edges = {glm::vec2(f.c), glm::vec2(f.c + f.u), glm::vec2(f.c + f.u + f.v), glm::vec2(f.c + f.v)};
  }
  const std::vector<float> turns = squaringTurns(b.angle, edges, within);
  return turns.empty() ? b.angle : b.angle + turns.front();
}

struct Counts {
  int overlaps = 0, outside = 0;
};

Counts count(const AnchorScene& scene, const SceneBounds& sb, const BoxSolverOptions& opt) {
  Counts c;
  const auto& o = scene.objects;
  for (std::size_t i = 0; i < o.size(); ++i) {
    for (std::size_t j = i + 1; j < o.size(); ++j)
      if (penetration(o[i], o[j], sb.shelf, opt.tolerance).depth > 0) ++c.overlaps;
    if (outsideBounds(scene, sb, o[i], opt.tolerance) > opt.tolerance) ++c.outside;
  }
  return c;
}

}  // namespace

BoxSolverStats& BoxSolverStats::operator+=(const BoxSolverStats& o) {
  const int n = objects + o.objects;
  mean_move = n ? (mean_move * objects + o.mean_move * o.objects) / n : 0.0;
  scenes += o.scenes;
  objects = n;
  passes += o.passes;
  converged += o.converged;
  overlaps_before += o.overlaps_before;
  overlaps_after += o.overlaps_after;
  outside_before += o.outside_before;
  outside_after += o.outside_after;
  moved += o.moved;
  max_move = std::max(max_move, o.max_move);
  return *this;
}

float boxPenetration(const Box& a, const Box& b, bool with_y) {
  return static_cast<float>(penetration(a, b, with_y, 0.0).depth);
}

float footprintOutside(const Box& box, const Polygon2& floor) {
  const Floor f = makeFloor(floor);
  if (f.empty()) return 0.f;
  return static_cast<float>(worstFloorViolation(footprintOf(box), f, 0.0).depth);
}

BoxSolverStats solveBoxes(AnchorScene& scene, const BoxSolverOptions& opt) {
  if (opt.iterations < 1)
    throw ConfigError("box solver: iterations must be at least 1 (got " + std::to_string(opt.iterations) + ")");
  if (!(opt.gap >= 0) || !std::isfinite(opt.gap))
    throw ConfigError("box solver: gap must be finite and >= 0 (got " + std::to_string(opt.gap) + ")");
  if (!(opt.tolerance >= 0) || !std::isfinite(opt.tolerance))
    throw ConfigError("box solver: tolerance must be finite and >= 0 (got " + std::to_string(opt.tolerance) + ")");
  SceneBounds sb;
  sb.shelf = scene.room_type == "shelf";
  sb.floor = makeFloor(scene.floor);
  auto& o = scene.objects;
  std::vector<glm::vec3> start;
  for (const auto& b : o) start.push_back(b.position);

  BoxSolverStats st;
  st.scenes = 1;
  st.objects = static_cast<int>(o.size());
  Counts c = count(scene, sb, opt);
  st.overlaps_before = c.overlaps;
  st.outside_before = c.outside;
  while (st.passes < opt.iterations && (c.overlaps > 0 || c.outside > 0)) {
    ++st.passes;
    // Pairs, in file order, each push applied at once.
    for (std::size_t i = 0; i < o.size(); ++i)
      for (std::size_t j = i + 1; j < o.size(); ++j) {
        const Penetration p = penetration(o[i], o[j], sb.shelf, opt.tolerance);
        if (!(p.depth > 0)) continue;
        const double vi = o[i].volume(), vj = o[j].volume();
        const double wi = vj / (vi + vj), wj = vi / (vi + vj);
        const glm::dvec3 push = (p.depth + opt.gap) * p.dir;
        o[i].position = glm::vec3(glm::dvec3(o[i].position) - wi * push);
        o[j].position = glm::vec3(glm::dvec3(o[j].position) + wj * push);
      }
    // Bounds, box by box.
    for (auto& b : o) pullInside(scene, sb, b, opt);
    c = count(scene, sb, opt);
  }
  st.overlaps_after = c.overlaps;
  st.outside_after = c.outside;
  st.converged = c.overlaps == 0 && c.outside == 0 ? 1 : 0;
  double sum = 0;
  for (std::size_t i = 0; i < o.size(); ++i) {
    const double d = glm::length(glm::dvec3(o[i].position) - glm::dvec3(start[i]));
    if (o[i].position != start[i]) ++st.moved;
    sum += d;
    st.max_move = std::max(st.max_move, d);
  }
  st.mean_move = o.empty() ? 0.0 : sum / o.size();
  return st;
}

int pullInsideBounds(AnchorScene& scene, const BoxSolverOptions& opt, float square_within) {
  SceneBounds sb;
  sb.shelf = scene.room_type == "shelf";
  sb.floor = makeFloor(scene.floor);
  int moved = 0;
  for (auto& b : scene.objects) {
    if (!(outsideBounds(scene, sb, b, opt.tolerance) > opt.tolerance)) continue;
    // Squared with its bounds: a yaw a few degrees off turns a corner through the wall
    // while the centre is where it belongs; furniture stands square against it. A
    // shelf item keeps its yaw and moves by what its squared twin needs (most are
    // round; squared, neighbours side by side met face to face: shelves at jitter
    // collided more, I_p 0.73 -> 1.09 x 10^3, docs/results.md).
    const Box before = b;
    Box squared = b;
    squared.angle = squaredYaw(scene, sb, b, square_within);
    if (outsideBounds(scene, sb, squared, opt.tolerance) > opt.tolerance) pullInside(scene, sb, squared, opt);
    if (sb.shelf)
      b.position = squared.position;
    else
      b = squared;
    moved += b.position != before.position || b.angle != before.angle;
  }
  return moved;
}

BoxSolverStats solveBoxes(std::vector<AnchorScene>& scenes, const BoxSolverOptions& opt) {
  BoxSolverStats total;
  for (auto& s : scenes) total += solveBoxes(s, opt);
  return total;
}

Json toJson(const BoxSolverStats& s) {
  return Json{{"scenes", s.scenes},
              {"objects", s.objects},
              {"converged", s.converged},
              {"passes", s.passes},
              {"overlaps_before", s.overlaps_before},
              {"overlaps_after", s.overlaps_after},
              {"outside_before", s.outside_before},
              {"outside_after", s.outside_after},
              {"moved", s.moved},
              {"mean_move", s.mean_move},
              {"max_move", s.max_move}};
}

}  // namespace voxscene
