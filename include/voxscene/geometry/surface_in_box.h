// Where a mesh's surface lies inside an axis-aligned box: its triangles clipped to the
// box, exactly. A voxel box is as coarse as its pitch; the surface inside it says where
// the model really ends (a table leg 1.2 cm thick in a 2 cm voxel column).
#pragma once

#include <vector>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/mesh.h"

namespace voxscene {

class SurfaceInBox {
 public:
  explicit SurfaceInBox(const Mesh& mesh);  // keeps a reference: `mesh` must outlive it

  // The bounds of the parts of the triangles inside `region` (its faces included); empty
  // where none is inside.
  Aabb boundsInside(const Aabb& region) const;

 private:
  const Mesh& mesh_;
  std::vector<Aabb> triangle_bounds_;
};

}  // namespace voxscene
