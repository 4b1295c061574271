#include "voxscene/geometry/surface_in_box.h"

#include <array>

namespace voxscene {
namespace {

// A convex polygon: a triangle cut by at most six planes has at most nine corners.
struct Polygon {
  std::array<glm::dvec3, 9> p;
  int n = 0;
};

// The part of `in` on the side of the plane x[axis] = at that `keep_below` names.
Polygon clipped(const Polygon& in, int axis, double at, bool keep_below) {
  Polygon out;
  auto inside = [&](const glm::dvec3& v) { return keep_below ? v[axis] <= at : v[axis] >= at; };
  for (int i = 0; i < in.n; ++i) {
    const glm::dvec3& a = in.p[i];
    const glm::dvec3& b = in.p[(i + 1) % in.n];
    const bool ia = inside(a), ib = inside(b);
    if (ia && out.n < 9) out.p[out.n++] = a;
    if (ia != ib && out.n < 9) {
      const double t = (at - a[axis]) / (b[axis] - a[axis]);
      glm::dvec3 c = a + t * (b - a);
      c[axis] = at;  // exactly on the plane, whatever the rounding
      out.p[out.n++] = c;
    }
  }
  return out;
}

}  // namespace

SurfaceInBox::SurfaceInBox(const Mesh& mesh) : mesh_(mesh) {
  triangle_bounds_.reserve(mesh.triangles.size());
  for (const glm::ivec3& t : mesh.triangles) {
    Aabb b;
    for (int k = 0; k < 3; ++k) b.add(mesh.vertices[t[k]]);
    triangle_bounds_.push_back(b);
  }
}

Aabb SurfaceInBox::boundsInside(const Aabb& region) const {
  Aabb out;
  for (std::size_t i = 0; i < triangle_bounds_.size(); ++i) {
    const Aabb& tb = triangle_bounds_[i];
    if (glm::any(glm::lessThan(tb.hi, region.lo)) || glm::any(glm::greaterThan(tb.lo, region.hi))) continue;
    const glm::ivec3& t = mesh_.triangles[i];
    if (glm::all(glm::greaterThanEqual(tb.lo, region.lo)) && glm::all(glm::lessThanEqual(tb.hi, region.hi))) {
      out.add(tb);  // wholly inside
      continue;
    }
    Polygon poly;
    for (int k = 0; k < 3; ++k) poly.p[poly.n++] = glm::dvec3(mesh_.vertices[t[k]]);
    for (int axis = 0; axis < 3 && poly.n > 0; ++axis) {
      poly = clipped(poly, axis, region.lo[axis], false);
      if (poly.n > 0) poly = clipped(poly, axis, region.hi[axis], true);
    }
    for (int k = 0; k < poly.n; ++k) out.add(glm::clamp(glm::vec3(poly.p[k]), region.lo, region.hi));
  }
  return out;
}

}  // namespace voxscene
