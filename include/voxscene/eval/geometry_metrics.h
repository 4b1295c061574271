// The paper's geometric metrics (Appendix "Evaluation Metric Calculation Details"),
// computed on the placed CAD meshes, each voxelised as a solid: surface voxels at pitch
// s_e, then 3D hole filling (the paper's method: no ray parity).
//
//   s_ij = max(|Vi∩Vj| / |Vi|, |Vi∩Vj| / |Vj|),  I_p = mean over pairs i<j of s_ij
//   OR   = Σ_pairs |Vi∩Vj| / (Σ_i |Vi| − Σ_pairs |Vi∩Vj| + ε)
//   V_i^out = voxels of V_i whose centre's xz projection lies outside the floor polygon
//             dilated by η;  R_o = share of objects with V_i^out ≠ ∅,
//   R_vo = Σ|V_i^out| / Σ|V_i|.
// I_p and OR are returned as fractions; the paper's tables print them × 10³.
#pragma once

#include <cstddef>
#include <vector>

#include "voxscene/geometry/mesh.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/voxel/dense_grid.h"
#include "voxscene/voxel/solid_voxels.h"

namespace voxscene {

struct CollisionMetrics {
  double I_p = 0;  // fraction (× 10³ in the tables); 0 with fewer than two objects
  double OR = 0;   // fraction (× 10³ in the tables)
  std::size_t pairs = 0;
  std::size_t colliding_pairs = 0;  // pairs with |Vi∩Vj| > 0
};
CollisionMetrics collisionMetrics(const std::vector<OccupancyGrid>& solids, double epsilon = 1e-6);

struct FloorMetrics {
  double R_o = 0;   // share of objects with a voxel outside the dilated floor
  double R_vo = 0;  // share of voxels outside it
  std::size_t objects_out = 0, voxels_out = 0, voxels = 0;
};
// `floor`: room frame (x, z); `eta`: dilation, metres (0.02 in the paper).
FloorMetrics floorMetrics(const std::vector<OccupancyGrid>& solids, const Lattice& lattice, const Polygon2& floor,
                          float eta);

}  // namespace voxscene
