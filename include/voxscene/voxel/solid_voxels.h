// Placed CAD models as solid voxel sets on one shared lattice: surface voxels at the
// pitch, then 3D hole filling (the paper's evaluation voxelisation: no ray parity). The
// metrics (eval/), the settle and the collision-aware retrieval (retrieve/) intersect
// them voxel by voxel.
#pragma once

#include <cstddef>
#include <vector>

#include "voxscene/geometry/mesh.h"
#include "voxscene/voxel/dense_grid.h"

namespace voxscene {

// The solid voxel set of one mesh (room frame, metres) on `lattice`: the evaluation's
// voxelisation, which the settle's costs must match voxel for voxel.
OccupancyGrid solidVoxels(const Mesh& mesh, const Lattice& lattice);
// Its surface band only, unfilled: what a structure (a shelf's body) is to what stands in
// it. Filled, a cabinet's closed compartment (glass doors) would be solid where its
// items stand.
OccupancyGrid shellVoxels(const Mesh& mesh, const Lattice& lattice);
// Solid voxel sets of meshes (room frame, metres) on one lattice (the evaluation's:
// origin 0 unless a scorer's phase is imitated), so that sets of different objects can
// be intersected voxel by voxel. `threads` 0: one per hardware thread.
std::vector<OccupancyGrid> solidVoxelSets(const std::vector<Mesh>& meshes, const Lattice& lattice, int threads = 0);
// The same on the lattice of pitch `pitch` with origin 0.
std::vector<OccupancyGrid> solidVoxelSets(const std::vector<Mesh>& meshes, float pitch, int threads = 0);

// |A ∩ B| of two grids on the same lattice.
std::size_t intersectionCount(const OccupancyGrid& a, const OccupancyGrid& b);
std::size_t voxelCount(const OccupancyGrid& a);

}  // namespace voxscene
