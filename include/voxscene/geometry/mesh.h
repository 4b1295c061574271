// Triangle mesh with one material colour per triangle: what every reader returns and
// every voxeliser, renderer and exporter consumes. Units are whatever the source file
// uses (metres for 3D-FUTURE and our CAD folder).
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/aabb.h"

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

}  // namespace voxscene
