// OpenVDB's own way to a solid occupancy of a mesh, on our lattice: the reference that
// bench/voxelize_bench.cpp measures voxelizeMesh against (speed and voxel-by-voxel IoU).
//
// Lattice match: OpenVDB's index-space voxel ijk has its centre at the world point
// origin + (ijk + 0.5)·s when the transform is createLinearTransform(s) post-translated by
// origin + 0.5·s, which is exactly the centre of our voxel (i,j,k) (dense_grid.h). Both
// methods measure distance from that centre to the nearest triangle, as ours does.
//
// OpenVDB stays inside openvdb_reference.cpp; this header names only our types.
#pragma once

#include <cstddef>

#include <glm/glm.hpp>

#include "voxscene/geometry/mesh.h"
#include "voxscene/voxel/dense_grid.h"

namespace voxscene::bench {

enum class ReferenceMethod {
  // (a) tools::meshToUnsignedDistanceField; band = voxels with |d| <= b·s; then an
  //     exterior flood fill (6-connected) from the border of a box padded by ceil(b)+1
  //     voxels through non-band voxels; everything not reached is solid.
  UdfFlood,
  // (b) tools::meshToLevelSet (signed narrow band, half width ceil(b)+1 voxels) then
  //     tools::sdfInteriorMask (d < 0, including interior tiles) ∪ band |d| <= b·s.
  LevelSetInterior,
};

const char* toString(ReferenceMethod m);

struct ReferenceStats {
  std::size_t band_voxels = 0;      // |d| <= b·s inside the output box
  std::size_t interior_voxels = 0;  // solid but not band
  std::size_t solid_voxels = 0;
  double ms_openvdb = 0;  // the OpenVDB calls (mesh → grid, interior mask)
  double ms_dense = 0;    // our side: copy to the dense box, flood fill (a)
};

// Calls openvdb::initialize() once (thread-safe); the functions below call it too.
void initOpenVdb();

// Solid occupancy of `mesh` on `lattice` by method `m`, written over the box of voxels
// [lo, lo + dims) (lattice indices; pass the box of our own grid so the two compare voxel
// by voxel). `band` is b in voxel units (VoxelizeOptions::surface_band). The flood fill of
// (a) runs over a padded box that contains the whole mesh, whatever the output box.
// Threads: whatever tbb::global_control allows. Empty mesh → empty grid over the box.
OccupancyGrid referenceOccupancy(ReferenceMethod m, const Mesh& mesh, const Lattice& lattice, float band,
                                 const glm::ivec3& lo, const glm::ivec3& dims, ReferenceStats* stats = nullptr);

// The box voxelizer.h promises for ours: the lattice voxels the mesh bounds touch plus a
// margin of one voxel. Used when no grid of ours is at hand (tests).
void defaultBox(const Mesh& mesh, const Lattice& lattice, glm::ivec3* lo, glm::ivec3* dims);

// Voxel-by-voxel overlap of two grids on one lattice (boxes may differ; outside = 0).
struct Overlap {
  std::size_t a = 0, b = 0, both = 0, either = 0;
  double iou() const { return either == 0 ? 1.0 : double(both) / double(either); }
};
Overlap overlap(const OccupancyGrid& a, const OccupancyGrid& b);

std::size_t countSolid(const OccupancyGrid& g);

}  // namespace voxscene::bench
