// Solid voxelisation of one mesh (Appendix A.1, "Voxelization"): surface band, Embree
// ray parity for interiors, then morphological hole filling.
//
// A voxel is solid when any of these holds:
//  1. surface: its centre lies within `surface_band` voxels of a triangle;
//  2. enclosed: it cannot be reached from outside the mesh's bounds through
//     6-connected non-surface voxels (exterior flood fill = 3D hole filling);
//  3. parity: along at least two of the axes X, Y, Z a ray through its centre has an
//     even number of crossings (a consistent in/out count) and every such axis says
//     "inside". Open shells (a bed without a bottom, a sofa open at the back) leak in
//     the flood fill; rays that pass through the opening see an odd count and abstain,
//     the others still vote inside.
//
// Embree, the flood fill and the lattice arithmetic are hidden in the .cpp.
#pragma once

#include <cstddef>

#include "voxscene/geometry/mesh.h"
#include "voxscene/io/json_fwd.h"
#include "voxscene/voxel/dense_grid.h"

namespace voxscene {

struct VoxelizeOptions {
  float surface_band = 0.87f;  // b, voxel units (distance from voxel centre to a triangle)
  bool parity = true;
  bool hole_fill = true;
};

struct VoxelizeStats {
  std::size_t triangles = 0;
  std::size_t surface_voxels = 0;
  std::size_t enclosed_voxels = 0;  // added by the flood fill (not surface)
  std::size_t parity_voxels = 0;    // added by parity only (neither surface nor enclosed)
  std::size_t solid_voxels = 0;
  double ms_band = 0, ms_fill = 0, ms_parity = 0;  // phases (parity includes the BVH)
  double ms_bvh = 0;                                 // Embree BVH build, part of ms_parity
};

// The counts and phase times ("ms": their sum, BVH build inside parity).
Json toJson(const VoxelizeStats& s);

// Voxelises `mesh` (vertices in metres, any frame aligned with the lattice) on
// `lattice`. The result covers the mesh's bounds plus a margin of one voxel, so its
// border is always empty. An empty mesh gives an empty grid. Throws FormatError for
// non-finite vertices.
OccupancyGrid voxelizeMesh(const Mesh& mesh, const Lattice& lattice, const VoxelizeOptions& opt = {},
                           VoxelizeStats* stats = nullptr);

}  // namespace voxscene
