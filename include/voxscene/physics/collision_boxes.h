// An object's collision geometry for a physics engine: its solid voxels (the
// evaluation's voxelisation, solid_voxels.h) merged into a few boxes. A mesh geom would
// collide as its convex hull (a chair as a block); boxes keep the legs, the seat and the
// gap under a table.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/mesh.h"
#include "voxscene/voxel/dense_grid.h"

namespace voxscene {

struct CollisionBox {
  glm::vec3 centre{0.f};  // metres, in the frame of the mesh it was made from
  glm::vec3 half{0.f};    // half extents along that frame's axes
};

struct CollisionCompound {
  std::vector<CollisionBox> boxes;
  float pitch = 0.f;    // the voxel size the boxes were merged at (faces: exact to the asked pitch)
  double volume = 0.0;  // m^3, the boxes' sum (they do not overlap)
};

// The solid voxels of `solid` (on `lattice`) as disjoint boxes covering exactly them:
// greedily from the lowest voxel, each box grown along x, then z, then y.
std::vector<CollisionBox> mergeVoxelBoxes(const OccupancyGrid& solid, const Lattice& lattice);

// The mesh's solid voxels at `pitch` on the lattice whose origin is the mesh's lowest
// corner, merged into at most `max_boxes` boxes: merged at k times the pitch for the
// smallest k that fits (`pitch` of the result), each box then trimmed to the solid voxels
// it holds at `pitch` (and, while the cap allows, those holding the most air replaced by
// the exact boxes of their voxels). A face with no voxel of the model beyond it is put where
// the mesh's surface inside the box ends (its triangles clipped to the box), so that
// models that touch do not start inside each other; other faces are drawn in by half a
// voxel. All are clipped to the mesh's bounds (so the compound's bottom is the mesh's
// bottom; along an axis where the mesh is thinner than a voxel the boxes keep one
// voxel). An empty mesh gives no box. `fill_interior` false: the surface voxels only (no
// hole filling), for structure that encloses space meant for objects (a shelf's
// compartments behind doors or a closed front would fill up); of such a shell only the
// tops are put on the surface (its empty inside is not outside).
CollisionCompound collisionCompound(const Mesh& mesh, float pitch, int max_boxes, bool fill_interior = true);

}  // namespace voxscene
