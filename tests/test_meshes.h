// Inline test geometry with exact, hand-checkable answers.
#pragma once

#include "voxscene/geometry/mesh.h"

namespace testmesh {

// Axis-aligned box [lo, hi] as 12 outward-facing triangles. skip_face (0..5 = -X, +X,
// -Y, +Y, -Z, +Z) leaves one face out, making an open box.
inline voxscene::Mesh box(glm::vec3 lo, glm::vec3 hi, int skip_face = -1) {
  voxscene::Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int f = 0; f < 6; ++f) {
    if (f == skip_face) continue;
    const int* q = faces[f];
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
    m.triangle_material.push_back(-1);
    m.triangle_material.push_back(-1);
  }
  return m;
}

// A horizontal quad at height y spanning [lo, hi] in (x, z).
inline voxscene::Mesh quadY(float y, glm::vec2 lo, glm::vec2 hi) {
  voxscene::Mesh m;
  m.vertices = {{lo.x, y, lo.y}, {hi.x, y, lo.y}, {hi.x, y, hi.y}, {lo.x, y, hi.y}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}};
  m.triangle_material = {-1, -1};
  return m;
}

}  // namespace testmesh
