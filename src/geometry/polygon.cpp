#include "voxscene/geometry/polygon.h"

#include <algorithm>
#include <limits>

namespace voxscene {

double signedArea(const Polygon2& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const glm::vec2 u = p[i], v = p[(i + 1) % n];
    a += static_cast<double>(u.x) * v.y - static_cast<double>(v.x) * u.y;
  }
  return 0.5 * a;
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

}  // namespace voxscene
