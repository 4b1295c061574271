// CAD fitted to its voxels (beyond the paper): after retrieval, the placed
// model's box (half extents and centre in the object's yaw; the yaw itself is kept) is
// chosen so that the model's solid on the layout lattice matches the object's own
// generated voxels, instead of stretching the model to their bounding box (which grows
// with every stray voxel and made small objects up to 2x too big).
//
// The model's solid on the layout lattice is what the voxelizer would make of the placed
// mesh: every layout voxel whose centre lies within the surface band b·s of the mesh's
// solid (surface or interior). It is evaluated without re-voxelising: the raw mesh is
// voxelised once at a fine pitch (s/4) in its own frame, its distance transform taken,
// and each layout voxel centre mapped into the raw frame through the candidate box.
//
// Score of a candidate box (maximised by coordinate descent over the box's six faces in
// its own frame, steps s/2, s/4, s/8):
//   (|M ∩ V| − λ · |C ∩ X|) / |M ∪ V|
// M: the model's banded solid, V: the object's voxels, both over layout voxels that are
// free or the object's own (voxels of others were never the object's to take);
// C: the model's core (voxel centres inside its solid); X: everything outside the
// floor polygon (a room's walls, the air beside a shelf) and the interior of a
// voxelised structure (a shelf's boards, inside its footprint) and of the other objects (their voxels whose six neighbours are all
// occupied by others: the band of a board or of a neighbour that the object only
// touches is not a collision; the final settle handles what is finer than a voxel).
// An object that rests on something (the floor, a board, another object: an occupied
// voxel or y = 0 just below its box) keeps its bottom.
//
// Anchor first (beyond the paper): given the object's anchor, the model is first tried
// in the anchor's box (its bottom on the support where the object rests). When that
// costs no collision (C ∩ X empty: the anchor's place is free of the structure and of
// the other objects' voxels), the anchor is kept; else the nearest shift of the anchor's
// box in x/z (quarter-voxel steps, up to anchor_reach) that costs none; else the anchor's
// box at the best-scoring position within anchor_reach of the voxels' centre, whatever
// it costs (at the anchor itself where no such position meets the voxels). The
// planner's size is kept throughout: it is unbiased, where the voxels' box is not
// (exclusive write-back clips an object where its neighbours came first, and the model
// fitted face by face to such voxels came out at half its true volume); the passes at
// the CAD solids that follow undo the collisions, which they see model against model.
// The planner's box is the better estimate of where an object is wherever it leaves
// room for it (a model trained with anchor shifts moves objects by up to E voxels even
// from perfect anchors); the generated voxels decide the shape (retrieval), who gets
// contested space (X), and where an anchor whose place is taken goes. Without an anchor
// the model is fitted to the voxels face by face.
#pragma once

#include <cstdint>

#include "voxscene/geometry/box.h"
#include "voxscene/geometry/polygon.h"
#include "voxscene/geometry/mesh.h"
#include "voxscene/voxel/instance_grid.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

enum class FitPlacement { kAnchor, kAnchorShifted, kAnchorSizeAtVoxels, kVoxels };
// "anchor" | "anchor_shifted" | "anchor_size_at_voxels" | "voxels"
const char* toString(FitPlacement p);

struct VoxelFitOptions {
  float anchor_reach = 0.15f;  // metres: the largest shift of an anchor's box
  // λ: a model voxel deep inside another object or the structure is a collision a voxel
  // deep (at the evaluation's 2 cm: dozens of shared voxels), while a matched voxel only
  // adds fidelity; one such voxel outweighs ten matched ones.
  float collision_weight = 10.f;
  float max_grow = 1.5f;   // a half extent stays within [1/max_grow, max_grow] × the initial one
  int fine_divisions = 4;  // the raw mesh's solid at s / fine_divisions
};

// A raw mesh's solid and distance transform at a fine pitch, reusable for every object
// that takes the same model.
class FineSolid {
 public:
  // `vox`: the layout voxelizer's options (parity, hole filling); `layout_voxel`: s.
  FineSolid(const Mesh& raw_mesh, float layout_voxel, const VoxelizeOptions& vox, int divisions = 4);
  // Distance (metres, raw frame) from `p_raw` to the solid; 0 inside; a large value
  // outside the padded grid.
  float distance(const glm::vec3& p_raw) const;

 private:
  float pitch_ = 0;
  glm::ivec3 lo_{0}, dims_{0};
  std::vector<float> dist_;  // metres
};

struct VoxelFit {
  Box box;                     // the fitted box (room frame, yaw of the initial box)
  double iou = 0;              // |M ∩ V| / |M ∪ V| at the fitted box
  double initial_iou = 0;      // ... at the initial box
  std::size_t collisions = 0;  // |C ∩ X| at the fitted box
  FitPlacement placement = FitPlacement::kVoxels;
  // The last resort's shrink per canonical axis, already in `box` (result_retrieval.cpp;
  // 1: none).
  glm::vec3 shrink{1.f};
  // ... and its move (room frame, metres, y = 0), already in `box`.
  glm::vec3 move{0.f};
};

// Fits `solid` to the voxels of instance `id` of `grid`, starting from `initial` (the box
// the model would be stretched to). The model's raw box (`raw_centre`, `raw_half`: what
// placementMatrix scales onto a box) maps onto the candidate boxes. `band` is b in
// voxels (the layout voxelizer's surface band). `floor`: the scene's floor polygon (x, z;
// empty: none). With one, y = 0 is a floor to rest on and every voxel outside it is
// forbidden (a room's walls, the air beside a shelf: a shelf's floor is its footprint);
// structure inside it is voxelised meshes (a shelf's boards), forbidden only in its
// interior, like other objects.
VoxelFit fitToVoxels(const FineSolid& solid, const glm::vec3& raw_centre, const glm::vec3& raw_half,
                     const InstanceGrid& grid, std::int32_t id, const Box& initial, float band,
                     const Polygon2& floor, const VoxelFitOptions& opt = {}, const Box* anchor = nullptr);

// The fit's IoU, |M ∩ V| / |M ∪ V|, of `solid` placed in `box` against the voxels of
// instance `id` (what VoxelFit::iou records, for a box chosen elsewhere); `voxels_box`:
// a box holding all of the object's voxels (fitToVoxels' `initial`).
double voxelIou(const FineSolid& solid, const glm::vec3& raw_centre, const glm::vec3& raw_half,
                const InstanceGrid& grid, std::int32_t id, const Box& voxels_box, const Box& box, float band,
                const Polygon2& floor);

}  // namespace voxscene
