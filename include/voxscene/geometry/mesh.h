// Triangle mesh with one material colour per triangle: what every reader returns and
// every voxeliser, renderer and exporter consumes. Units are whatever the source file
// uses (metres for 3D-FUTURE and our CAD folder).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/box.h"

namespace voxscene {

struct Material {
  std::string name;
  glm::vec3 diffuse{0.8f};  // linear RGB in [0,1] (MTL Kd)
  float opacity = 1.f;      // MTL d
};

struct Mesh {
  std::vector<glm::vec3> vertices;      // [V] positions
  std::vector<glm::ivec3> triangles;    // [T] 0-based vertex indices, counter-clockwise
  std::vector<int> triangle_material;   // [T] index into materials, or -1
  std::vector<Material> materials;

  bool empty() const { return triangles.empty(); }
  Aabb bounds() const;  // over the vertices that triangles use

  // Applies an affine map to every vertex (normals are not stored, so nothing else).
  void transform(const glm::mat4& m);
  // Appends another mesh, keeping its materials.
  void append(const Mesh& other);
  // Drops triangles whose vertices are not finite or whose area is below `min_area`
  // (units²); returns how many were dropped. Unused vertices are kept.
  std::size_t removeDegenerate(float min_area = 0.f);
  // Sum of triangle areas (units²).
  double surfaceArea() const;
};

// The highest point of `supports` on the vertical line through (x, z) = `xz` at or below
// height `from_y`, or nullopt where the line meets none of them there. Same frame for
// all; triangles whose x–z projection has no area are ignored.
std::optional<float> supportHeight(const std::vector<const Mesh*>& supports, const glm::vec2& xz, float from_y);

// Moves `box` up or down so that its bottom rests on the highest point of `supports`
// under its centre, at or below that centre (supportHeight), where there is one;
// returns whether there was. An object sunk into a board (by less than half its height)
// rises onto it, one floating above it drops onto it, however high; one whose centre is
// inside a board (an odd number of the supports' surfaces above it) rises onto the
// board's top where that is within its height (else the board's underside would hold it).
bool standOnSupport(Box& box, const std::vector<const Mesh*>& supports);

}  // namespace voxscene
