#include "voxscene/geometry/polygon.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <unordered_map>

namespace voxscene {

double signedArea(const Polygon2& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const glm::vec2 u = p[i], v = p[(i + 1) % n];
    a += static_cast<double>(u.x) * v.y - static_cast<double>(v.x) * u.y;
  }
  return 0.5 * a;
}

PolygonBounds polygonBounds(const Polygon2& p) {
  PolygonBounds b{p.at(0), p.at(0)};
  for (const auto& q : p) b.lo = glm::min(b.lo, q), b.hi = glm::max(b.hi, q);
  return b;
}

Polygon2 normalisePolygon(const Polygon2& in) {
  Polygon2 p = in;
  if (p.size() > 1 && p.front() == p.back()) p.pop_back();
  if (signedArea(p) < 0) std::reverse(p.begin(), p.end());
  return p;
}

bool pointInPolygon(const Polygon2& p, const glm::vec2& q) {
  bool inside = false;
  for (std::size_t i = 0, n = p.size(), j = n - 1; i < n; j = i++) {
    const glm::vec2 a = p[i], b = p[j];
    if ((a.y > q.y) != (b.y > q.y)) {
      const float x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (q.x < x) inside = !inside;
    }
  }
  return inside;
}

namespace {
double cross(glm::dvec2 o, glm::dvec2 a, glm::dvec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
bool segmentsIntersect(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}
}  // namespace

bool isSimplePolygon(const Polygon2& p) {
  const std::size_t n = p.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;
      if (segmentsIntersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return false;
    }
  return true;
}

std::vector<glm::ivec3> triangulatePolygon(const Polygon2& in) {
  std::vector<glm::ivec3> tris;
  if (in.size() < 3) return tris;
  std::vector<int> idx(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) idx[i] = static_cast<int>(i);
  if (signedArea(in) < 0) std::reverse(idx.begin(), idx.end());
  auto convex = [&](int a, int b, int c) { return cross(in[a], in[b], in[c]) > 0; };
  auto inside = [&](int p, int a, int b, int c) {
    return cross(in[a], in[b], in[p]) >= 0 && cross(in[b], in[c], in[p]) >= 0 && cross(in[c], in[a], in[p]) >= 0;
  };
  // Clip one ear at a time; a polygon without a clean ear (degenerate input) ends
  // with a fan of what is left rather than looping.
  while (idx.size() > 3) {
    const std::size_t n = idx.size();
    bool clipped = false;
    for (std::size_t i = 0; i < n && !clipped; ++i) {
      const int a = idx[(i + n - 1) % n], b = idx[i], c = idx[(i + 1) % n];
      if (!convex(a, b, c)) continue;
      bool empty = true;
      for (int p : idx)
        if (p != a && p != b && p != c && inside(p, a, b, c)) {
          empty = false;
          break;
        }
      if (!empty) continue;
      tris.emplace_back(a, b, c);
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) break;
  }
  for (std::size_t i = 1; i + 1 < idx.size(); ++i) tris.emplace_back(idx[0], idx[i], idx[i + 1]);
  return tris;
}

float distanceToPolygonBoundary(const Polygon2& poly, const glm::vec2& p) {
  float best = std::numeric_limits<float>::max();
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const glm::vec2 a = poly[i], b = poly[(i + 1) % n];
    const glm::vec2 ab = b - a;
    const float len2 = glm::dot(ab, ab);
    const float t = len2 > 0.f ? std::clamp(glm::dot(p - a, ab) / len2, 0.f, 1.f) : 0.f;
    best = std::min(best, glm::length(p - (a + t * ab)));
  }
  return best;
}

// ---------------------------------------------------------------------------------
// Boundary loops of triangulated floors.

namespace {

constexpr double kWeldEps = 1e-4;  // metres: vertices closer than this are one

// Welds points in the x–z plane with a hash grid of cell kWeldEps (checks the 3x3
// neighbourhood, so any two points within kWeldEps meet).
class Welder {
 public:
  int add(const glm::dvec2& p) {
    const std::int64_t cx = cell(p.x), cz = cell(p.y);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        auto it = grid_.find(key(cx + dx, cz + dz));
        if (it == grid_.end()) continue;
        for (int id : it->second)
          if (glm::length(points_[id] - p) <= kWeldEps) return id;
      }
    const int id = static_cast<int>(points_.size());
    points_.push_back(p);
    grid_[key(cx, cz)].push_back(id);
    return id;
  }
  const std::vector<glm::dvec2>& points() const { return points_; }

 private:
  static std::int64_t cell(double v) { return static_cast<std::int64_t>(std::floor(v / kWeldEps)); }
  static std::uint64_t key(std::int64_t a, std::int64_t b) {
    return (static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ull) ^ static_cast<std::uint64_t>(b);
  }
  std::vector<glm::dvec2> points_;
  std::unordered_map<std::uint64_t, std::vector<int>> grid_;
};

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

double loopArea(const std::vector<int>& loop, const std::vector<glm::dvec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    a += cross2(p[loop[i]], p[loop[(i + 1) % loop.size()]]);
  return 0.5 * a;
}

}  // namespace

std::vector<glm::dvec2> largestBoundaryLoop(const std::vector<glm::dvec2>& points,
                                            const std::vector<glm::ivec3>& triangles) {
  Welder welder;
  std::vector<int> id_of(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) id_of[i] = welder.add(points[i]);
  std::vector<glm::ivec3> tris;
  tris.reserve(triangles.size());
  for (const auto& t : triangles) tris.emplace_back(id_of[t.x], id_of[t.y], id_of[t.z]);
  const auto& p = welder.points();

  // Orient every triangle counter-clockwise so that shared edges run both ways.
  std::vector<std::pair<int, int>> edges;
  for (auto t : tris) {
    const double a = cross2(p[t.y] - p[t.x], p[t.z] - p[t.x]);
    if (t.x == t.y || t.y == t.z || t.x == t.z || std::abs(a) < 1e-12) continue;
    if (a < 0) std::swap(t.y, t.z);
    edges.emplace_back(t.x, t.y);
    edges.emplace_back(t.y, t.z);
    edges.emplace_back(t.z, t.x);
  }

  // Split edges at vertices lying on them (T-junctions between floor pieces), so that
  // the pieces' shared edges cancel. Quadratic, so only for floor-sized inputs.
  if (edges.size() * p.size() <= 20'000'000) {
    std::vector<std::pair<int, int>> split;
    for (const auto& [a, b] : edges) {
      const glm::dvec2 d = p[b] - p[a];
      const double len2 = glm::dot(d, d);
      std::vector<std::pair<double, int>> on;
      for (int v = 0; v < static_cast<int>(p.size()); ++v) {
        if (v == a || v == b) continue;
        const double t = glm::dot(p[v] - p[a], d) / len2;
        if (t <= 0 || t >= 1) continue;
        if (std::abs(cross2(d, p[v] - p[a])) / std::sqrt(len2) <= kWeldEps) on.emplace_back(t, v);
      }
      std::sort(on.begin(), on.end());
      int prev = a;
      for (const auto& tv : on) {
        split.emplace_back(prev, tv.second);
        prev = tv.second;
      }
      split.emplace_back(prev, b);
    }
    edges.swap(split);
  }

  // Boundary edges: directed edges not cancelled by their reverse.
  std::map<std::pair<int, int>, int> count;
  for (const auto& e : edges) ++count[e];
  std::vector<std::vector<int>> out(p.size());  // outgoing boundary edges, by target
  for (const auto& [e, n] : count) {
    auto rev = count.find({e.second, e.first});
    const int m = n - (rev == count.end() ? 0 : rev->second);
    for (int k = 0; k < m; ++k) out[e.first].push_back(e.second);
  }

  // Chain into loops. At a vertex with several ways on, take the leftmost turn: with the
  // floor on the left, that keeps loops that touch at a vertex apart.
  auto turn = [&](int u, int v, int w) {
    if (w == u) return -10.0;  // a U-turn only as the last resort
    const glm::dvec2 din = p[v] - p[u], dout = p[w] - p[v];
    return std::atan2(cross2(din, dout), glm::dot(din, dout));
  };
  std::vector<int> best_loop;
  double best_area = 0;
  for (int s = 0; s < static_cast<int>(p.size()); ++s) {
    while (!out[s].empty()) {
      const int first = out[s].back();
      out[s].pop_back();
      std::vector<int> loop = {s};
      int u = s, v = first;
      bool closed = false;
      while (true) {
        if (v == s) {
          // Close unless another way on from s turns further left than the first edge.
          double best_other = -1e9;
          for (int w : out[s]) best_other = std::max(best_other, turn(u, v, w));
          if (out[s].empty() || turn(u, v, first) >= best_other) {
            closed = true;
            break;
          }
        }
        if (out[v].empty()) break;  // open chain: not a boundary loop, dropped
        loop.push_back(v);
        std::size_t pick = 0;
        for (std::size_t k = 1; k < out[v].size(); ++k)
          if (turn(u, v, out[v][k]) > turn(u, v, out[v][pick])) pick = k;
        const int w = out[v][pick];
        out[v].erase(out[v].begin() + static_cast<std::ptrdiff_t>(pick));
        u = v;
        v = w;
        if (loop.size() > edges.size() + 1) break;  // cannot happen; guards the loop
      }
      if (!closed || loop.size() < 3) continue;
      const double area = loopArea(loop, p);
      if (std::abs(area) > std::abs(best_area)) {
        best_area = area;
        best_loop = std::move(loop);
      }
    }
  }

  // Drop vertices where the outline runs straight on (triangulation seams, T-junctions).
  std::vector<glm::dvec2> poly;
  const std::size_t n = best_loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a = p[best_loop[(i + n - 1) % n]], b = p[best_loop[i]], c = p[best_loop[(i + 1) % n]];
    const glm::dvec2 d1 = b - a, d2 = c - b;
    const bool straight = std::abs(cross2(d1, d2)) <= 1e-9 * glm::length(d1) * glm::length(d2) &&
                          glm::dot(d1, d2) > 0;
    if (!straight) poly.push_back(b);
  }
  if (best_area < 0) std::reverse(poly.begin(), poly.end());
  return poly;
}

}  // namespace voxscene
