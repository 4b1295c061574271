// The passes that place one scene's chosen models at their CAD solids, after retrieval
// chose them (beyond the paper, which stretches each model to its voxels' box and stops):
//   fit()        each model fitted to its object's voxels, anchor first (voxel_fit.h),
//                from the anchors or their separation (anchor_trust.h), a shelf's items
//                on their boards; then the anchor shift: each model kept at its anchor
//                takes the nearest free place within E layout voxels;
//   settle()     the bounded settle (settle.h);
//   lastResort() what still collides after the settle: shrunk in x/z where it stands,
//                then moved to the nearest place of fewer collisions within E voxels,
//                and what collides deeper than that to the nearest free place within
//                the depth of its collision (separate()).
// Each pass updates placed[n].matrix; fits() and settled() are what objects.json records
// (docs/formats.md §5: `fit`, `settle`). Private to retrieve/result_retrieval.cpp.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "voxscene/config.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/retrieve/retriever.h"
#include "voxscene/retrieve/settle.h"
#include "voxscene/retrieve/voxel_fit.h"
#include "voxscene/voxel/instance_grid.h"
#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

class ScenePlacement {
 public:
  // `placed[n]` is the model chosen for queries[n] (the object with instance id ids[n]
  // in `grid`, generated from anchors[n]); `dir` is the result folder (the structure's
  // meshes are relative to it); `grid` may be empty where the method needs no voxels.
  ScenePlacement(const AssetIndex& index, const ProjectConfig& cfg, const RetrieveOptions& opt,
                 const ResultScene& scene, const std::filesystem::path& dir, const InstanceGrid& grid,
                 const std::vector<RetrievalObject>& queries, const std::vector<Box>& anchors,
                 std::vector<std::int32_t> ids, std::vector<Placement>& placed);

  void fit();
  void settle();
  void lastResort();

  const std::vector<std::optional<VoxelFit>>& fits() const { return fits_; }
  const std::vector<std::optional<SettleMove>>& settled() const { return settled_; }
  // objects.json's `anchor_trust` where the fit ran anchor first (null otherwise).
  const Json& anchorTrust() const { return trust_json_; }

 private:
  const Mesh& rawMesh(int asset);
  const FineSolid& fineSolidOf(int asset);
  const std::vector<Mesh>& structureMeshes();
  const std::vector<const Mesh*>& supports();  // what a shelf's items stand on
  // A fitted `box` of a `category` on what is under it: a shelf's item on the board
  // below, a room's furniture on the floor (the starts keep the planner's heights: the
  // anchor trust and the fit were chosen on them).
  void standOnWhatIsUnder(Box& box, const std::string& category);
  // The chosen models as settle objects (those with a model), each placed in boxes[n];
  // `of[k]`: the object of the k-th.
  std::vector<SettleObject> settleObjectsOf(const std::vector<Box>& boxes, std::vector<std::size_t>& of);
  // Model n's box before the settle (fitted, or its voxels').
  Box unsettledBox(std::size_t n) const;
  // Whether fitted model n still collides after the settle.
  bool stuck(std::size_t n) const;
  // Every model's box after the settle; `any_stuck`: whether one is stuck().
  std::vector<Box> settledBoxes(bool& any_stuck) const;
  // Fitted model n's IoU with its object's voxels at its fitted box.
  double fittedIou(std::size_t n);
  // Fitted model n's IoU and matrix anew after its box changed.
  void refitted(std::size_t n);
  void anchorShift(const std::vector<Box>& anchor_boxes, const std::vector<bool>& at_anchor,
                   const std::vector<glm::vec2>& to_anchor);
  void lastResortShrink();
  // The models as they stand after the settle, each preferring its anchor (of[k]: the
  // object of the k-th), for the last resort's move and the separation; none where no
  // model is stuck().
  std::vector<SettleObject> settledTowardsAnchors(std::vector<std::size_t>& of);
  void lastResortMove();
  void separate();
  // The moves of a last resort's settle (of[k]: the object of moves[k]) applied to the
  // fits as their `move`.
  void applyMoves(const std::vector<SettleMove>& moves, const std::vector<std::size_t>& of);

  const AssetIndex& index_;
  const RetrieveOptions& opt_;
  const ResultScene& scene_;
  const std::filesystem::path dir_;
  const InstanceGrid& grid_;
  const std::vector<RetrievalObject>& queries_;
  const std::vector<Box>& anchors_;
  const std::vector<std::int32_t> ids_;  // instance ids in the layout grid
  std::vector<Placement>& placed_;
  const bool shelf_;
  SettleOptions sopt_;
  Polygon2 bounds_;     // what the models stay inside: the floor, or a shelf's body
  float anchor_reach_;  // metres: E layout voxels, what the model was trained to correct
  VoxelizeOptions vox_;  // the layout's voxelizer

  std::vector<std::optional<VoxelFit>> fits_;
  std::vector<std::optional<SettleMove>> settled_;
  std::vector<float> shrink_left_;  // the final settle's shrink bound, < 0: its own
  Json trust_json_;

  std::map<int, std::shared_ptr<const Mesh>> meshes_;
  std::map<int, std::unique_ptr<FineSolid>> solids_;
  std::vector<Mesh> structure_;
  bool structure_read_ = false;
  std::vector<const Mesh*> boards_;
};

}  // namespace voxscene
