#include "retrieve/scene_placement.h"

#include <algorithm>
#include <cmath>

#include "voxscene/io/class_table.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/retrieve/anchor_trust.h"
#include "voxscene/voxel/room_voxelizer.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

// What the placed models must stay inside: the floor, or a shelf's body (its first
// structure box's footprint; the result's floor is wider than the shelf).
Polygon2 placementBounds(const ResultScene& scene, bool shelf) {
  if (!shelf || scene.structure.empty()) return scene.floor;
  const Box& body = scene.structure.front().box;
  Polygon2 footprint;
  for (const glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
    const glm::vec3 p = body.toWorld(glm::vec3(c.x * body.size.x, 0.f, c.y * body.size.z));
    footprint.emplace_back(p.x, p.z);
  }
  return footprint;
}

}  // namespace

ScenePlacement::ScenePlacement(const AssetIndex& index, const ProjectConfig& cfg, const RetrieveOptions& opt,
                               const ResultScene& scene, const fs::path& dir, const InstanceGrid& grid,
                               const std::vector<RetrievalObject>& queries,
                               const std::vector<Box>& anchors, std::vector<std::int32_t> ids,
                               std::vector<Placement>& placed)
    : index_(index),
      opt_(opt),
      scene_(scene),
      dir_(dir),
      grid_(grid),
      queries_(queries),
      anchors_(anchors),
      ids_(std::move(ids)),
      placed_(placed),
      shelf_(scene.room_type == "shelf"),
      fits_(placed.size()),
      settled_(placed.size()),
      shrink_left_(placed.size(), -1.f) {
  const float layout_voxel = scene.voxel_size;
  // The evaluation's pitch; on shelves at most one layout voxel, the settle's bound, so
  // that one lattice step is within it.
  sopt_.pitch = opt.settle_pitch > 0 ? opt.settle_pitch : (shelf_ ? std::min(evaluationPitch(true), layout_voxel) : evaluationPitch(false));
  sopt_.max_move = opt.settle_max_move > 0 ? opt.settle_max_move : layout_voxel;
  sopt_.max_shrink = opt.settle_max_shrink;
  sopt_.contact_ok = opt.settle_contact_ok;
  sopt_.structure_contact_ok = shelf_;  // items stand on boards
  sopt_.stay_supported = shelf_;        // and stay on them
  sopt_.max_turn_deg = opt.settle_max_turn_deg;
  bounds_ = placementBounds(scene, shelf_);
  // An anchor is shifted at most by what the model was trained to correct (E voxels).
  const glm::ivec3 E = cfg.block.shift_extent;
  anchor_reach_ = static_cast<float>(std::max(1, std::max(E.x, E.z))) * layout_voxel;
  vox_ = voxelizeOptions(cfg.voxel);
}

const Mesh& ScenePlacement::rawMesh(int asset) {
  auto& m = meshes_[asset];
  if (!m) m = std::make_shared<const Mesh>(readObj(index_.assets()[asset].obj_path));
  return *m;
}

const FineSolid& ScenePlacement::fineSolidOf(int asset) {
  auto& s = solids_[asset];
  if (!s) s = std::make_unique<FineSolid>(rawMesh(asset), grid_.lattice().voxel_size, vox_);
  return *s;
}

const std::vector<Mesh>& ScenePlacement::structureMeshes() {
  if (!structure_read_)
    for (const auto& s : scene_.structure) {
      if (s.mesh.empty()) continue;
      const fs::path mp = fs::path(s.mesh).is_absolute() ? fs::path(s.mesh) : dir_ / s.mesh;
      Mesh m = readObj(mp);
      m.transform(boxFitMatrix(m.bounds(), s.box));
      structure_.push_back(std::move(m));
    }
  structure_read_ = true;
  return structure_;
}

const std::vector<const Mesh*>& ScenePlacement::supports() {
  if (shelf_ && boards_.empty())
    for (const Mesh& m : structureMeshes()) boards_.push_back(&m);
  return boards_;
}

// How far above the floor a room's object may start and still be taken to stand on it: a
// planner's size error lifts a tall object's bottom by up to a few tenths of its height
// (15 % of a 2 m wardrobe is 30 cm); anything higher is mounted or stands on something.
constexpr float kFloorReach = 0.4f;

void ScenePlacement::standOnWhatIsUnder(Box& box, const std::string& category) {
  if (shelf_) {
    standOnSupport(box, supports());
    return;
  }
  // In a room, what does not hang stands on the floor: floating, it would drop; sunk
  // into it, a physics engine throws it up (docs/placement.md). Its top stays where the
  // planner put it where that changes its height by less than half (the box reaches
  // down or up to the floor, which halves a size error's effect on the centre); else
  // the box moves down or up whole. Exact anchors stand on it already and are left as
  // they are, to the bit.
  const float bottom = box.position.y - box.size.y, top = box.position.y + box.size.y;
  if (hangsFromCeiling(category) || bottom > kFloorReach || std::abs(bottom) <= 1e-3f) return;
  const float stretch = top / std::max(1e-6f, top - bottom);
  if (stretch > 1.f / 1.5f && stretch < 1.5f)
    box.position.y = box.size.y = 0.5f * top;
  else
    box.position.y = box.size.y;
}

std::vector<SettleObject> ScenePlacement::settleObjectsOf(const std::vector<Box>& boxes,
                                                          std::vector<std::size_t>& of) {
  std::vector<SettleObject> so;
  of.clear();
  for (std::size_t n = 0; n < placed_.size(); ++n) {
    if (placed_[n].asset < 0) continue;
    SettleObject o;
    o.mesh = rawMesh(placed_[n].asset);
    o.mesh.transform(placementMatrix(index_.assets()[placed_[n].asset], boxes[n]));
    o.box = boxes[n];
    so.push_back(std::move(o));
    of.push_back(n);
  }
  return so;
}

Box ScenePlacement::unsettledBox(std::size_t n) const { return fits_[n] ? fits_[n]->box : queries_[n].box; }

std::vector<Box> ScenePlacement::settledBoxes(bool& any_stuck) const {
  std::vector<Box> boxes(placed_.size());
  any_stuck = false;
  for (std::size_t n = 0; n < placed_.size(); ++n) {
    boxes[n] = settled_[n] ? settled_[n]->applied(unsettledBox(n)) : unsettledBox(n);
    any_stuck |= stuck(n);
  }
  return boxes;
}

bool ScenePlacement::stuck(std::size_t n) const { return fits_[n] && settled_[n] && settled_[n]->cost_after > 0; }

double ScenePlacement::fittedIou(std::size_t n) {
  const IndexedAsset& asset = index_.assets()[placed_[n].asset];
  return voxelIou(fineSolidOf(placed_[n].asset), asset.centre, asset.half_size, grid_, ids_[n], queries_[n].box,
                  fits_[n]->box, vox_.surface_band, scene_.floor);
}

void ScenePlacement::refitted(std::size_t n) {
  const IndexedAsset& asset = index_.assets()[placed_[n].asset];
  fits_[n]->iou = fittedIou(n);
  placed_[n].matrix = settled_[n]->matrix(fits_[n]->box) * placementMatrix(asset, fits_[n]->box);
}

void ScenePlacement::fit() {
  VoxelFitOptions fit_opt;
  fit_opt.anchor_reach = anchor_reach_;
  std::vector<Box> anchor_boxes(placed_.size());
  std::vector<bool> at_anchor(placed_.size(), false);                // placed at (or shifted off) the anchor
  std::vector<glm::vec2> to_anchor(placed_.size(), glm::vec2(0.f));  // x/z from the start to the anchor
  // Where each object starts from: its anchor, or in a scene whose anchors, furnished
  // with the chosen models, collide with each other, their separation moved towards
  // the voxels (anchor_trust.h); on a shelf, in x/z inside its body (items on
  // different boards do not meet), and the support below decides the height.
  AnchorStarts starts{0.0, false, 0.f, anchors_};
  if (opt_.anchor_first && !bounds_.empty()) {
    std::vector<glm::vec3> voxel_centres;
    for (const RetrievalObject& q : queries_) voxel_centres.push_back(q.box.position);
    std::vector<std::size_t> of;
    const std::vector<SettleObject> at_anchors = settleObjectsOf(anchors_, of);
    AnchorTrustOptions trust = opt_.anchor_trust;
    if (opt_.anchor_starts == AnchorStartMode::kAnchors) trust.untrusted = 1.0;  // no crowding exceeds it
    if (opt_.anchor_starts == AnchorStartMode::kSolved) trust.untrusted = -1.0;
    trust.max_solver_move = 2.f * fit_opt.anchor_reach;
    starts = anchorStarts(anchors_, voxel_centres, bounds_, anchorCrowding(at_anchors, sopt_.pitch), trust);
    trust_json_ = {{"crowding", starts.crowding}, {"solved", starts.solved}, {"voxel_weight", starts.voxel_weight}};
  }
  // A shelf's items stand on its boards: each starts with its bottom on the highest
  // surface of the structure under its centre, at or below that centre (the
  // evaluation's support, shelf_metrics.h); a planner's height error sinks an item
  // into a board or lifts it off, and no move in x/z mends either.
  for (Box& b : starts.boxes) standOnSupport(b, supports());
  for (std::size_t n = 0; n < placed_.size(); ++n) {
    const int a = placed_[n].asset;
    if (a < 0) continue;
    const IndexedAsset& asset = index_.assets()[a];
    const Box& anchor = starts.boxes[n];
    fits_[n] = fitToVoxels(fineSolidOf(a), asset.centre, asset.half_size, grid_, ids_[n], queries_[n].box,
                           vox_.surface_band, scene_.floor, fit_opt, opt_.anchor_first ? &anchor : nullptr);
    standOnWhatIsUnder(fits_[n]->box, anchors_[n].category);  // on what is under it where it went
    anchor_boxes[n] = fits_[n]->box;
    if (fits_[n]->placement == FitPlacement::kAnchor || fits_[n]->placement == FitPlacement::kAnchorShifted) {
      // The anchor's box as the fit made it (on its support), back at the anchor.
      anchor_boxes[n].position.x = anchor.position.x;
      anchor_boxes[n].position.z = anchor.position.z;
      at_anchor[n] = true;
    } else if (fits_[n]->placement == FitPlacement::kAnchorSizeAtVoxels) {
      // The anchor's box at the voxels: it comes back towards the anchor as far as free.
      to_anchor[n] =
          glm::vec2(anchor.position.x - anchor_boxes[n].position.x, anchor.position.z - anchor_boxes[n].position.z);
      at_anchor[n] = true;
    }
    placed_[n].matrix = placementMatrix(asset, anchor_boxes[n]);
  }
  if (opt_.anchor_first && std::any_of(at_anchor.begin(), at_anchor.end(), [](bool b) { return b; }))
    anchorShift(anchor_boxes, at_anchor, to_anchor);
}

// Anchor first at the CAD solids: the fit tested each anchor against the others'
// generated voxels (a 7.5 cm lattice, where they may not end up); now that every model
// is placed, each model kept at its anchor or shifted off it starts from the anchor
// again and takes the nearest place within anchor_reach where its solid, shrunk by at
// most the settle's bound, is free of the others' solids, the structure and the walls
// (anchorShiftOptions); one with the anchor's size at the voxels moves towards its
// anchor as far as that is free. Models fitted to their voxels stay where the fit put
// them. The final settle may shrink them by what is left of its bound.
void ScenePlacement::anchorShift(const std::vector<Box>& anchor_boxes, const std::vector<bool>& at_anchor,
                                 const std::vector<glm::vec2>& to_anchor) {
  std::vector<std::size_t> of;
  std::vector<SettleObject> so = settleObjectsOf(anchor_boxes, of);
  for (std::size_t k = 0; k < so.size(); ++k) {
    so[k].max_move = at_anchor[of[k]] ? anchor_reach_ : 0.f;
    so[k].preferred = to_anchor[of[k]];
  }
  const SettleOptions shift = anchorShiftOptions(sopt_, anchor_reach_);
  const std::vector<SettleMove> moves = settleObjects(so, bounds_, structureMeshes(), shift);
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const std::size_t n = of[k];
    if (!at_anchor[n]) continue;
    fits_[n]->box = moves[k].applied(anchor_boxes[n]);  // moved, shrunk in x/z, squared with a wall
    shrink_left_[n] = remainingShrink(moves[k].scale, sopt_.max_shrink);
    fits_[n]->iou = fittedIou(n);
    const glm::vec2 off = glm::vec2(moves[k].translation.x, moves[k].translation.z) - to_anchor[n];
    if (fits_[n]->placement != FitPlacement::kAnchorSizeAtVoxels || glm::length(off) < 1e-4f)
      fits_[n]->placement = glm::length(off) > 1e-4f ? FitPlacement::kAnchorShifted : FitPlacement::kAnchor;
    placed_[n].matrix = placementMatrix(index_.assets()[placed_[n].asset], fits_[n]->box);
  }
}

void ScenePlacement::settle() {
  std::vector<Box> boxes(placed_.size());
  for (std::size_t n = 0; n < placed_.size(); ++n) boxes[n] = unsettledBox(n);
  std::vector<std::size_t> of;
  std::vector<SettleObject> so = settleObjectsOf(boxes, of);
  for (std::size_t k = 0; k < so.size(); ++k) so[k].max_shrink = shrink_left_[of[k]];
  const std::vector<SettleMove> moves = settleObjects(so, bounds_, structureMeshes(), sopt_);
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const std::size_t n = of[k];
    settled_[n] = moves[k];
    placed_[n].matrix = moves[k].matrix(so[k].box) * placed_[n].matrix;
  }
}

void ScenePlacement::lastResort() {
  lastResortShrink();
  lastResortMove();
  if (opt_.separate) separate();
}

// A model kept at its planner's size (the fit keeps it wherever the anchor's place is
// taken) that still collides after the settle is shrunk in x/z where it stands, down to
// 1/max_grow of its extent (the range the fit itself may size a model in), as far as
// the collisions it removes are worth the solid it gives up; both of two colliding
// models give way (lastResortOptions). It runs again on the models voxelised anew
// while it frees something (the settle maps a shrunk model's voxels, which it sees
// thinner than they are), each model's shrink bound what is left of 1/max_grow.
void ScenePlacement::lastResortShrink() {
  const float reach = 1.f - 1.f / VoxelFitOptions{}.max_grow;
  for (int pass = 0; pass < 3; ++pass) {
    bool any_stuck = false;
    const std::vector<Box> now = settledBoxes(any_stuck);
    if (pass == 0 && !any_stuck) break;
    std::vector<std::size_t> of;
    std::vector<SettleObject> at = settleObjectsOf(now, of);
    for (std::size_t k = 0; k < at.size(); ++k) {
      const std::size_t n = of[k];
      at[k].max_move = 0.f;
      // The first pass shrinks what the settle left colliding; later ones whatever
      // still collides once voxelised anew (the settle's own cost decides).
      at[k].max_shrink =
          fits_[n] && (pass > 0 || settled_[n]->cost_after > 0) ? remainingShrink(fits_[n]->shrink, reach) : 0.f;
    }
    const std::vector<SettleMove> last = settleObjects(at, bounds_, structureMeshes(), lastResortOptions(sopt_, reach));
    bool freed = false;
    for (std::size_t k = 0; k < last.size(); ++k) {
      const std::size_t n = of[k];
      if (!fits_[n] || !settled_[n]) continue;
      if (pass > 0) settled_[n]->cost_after = last[k].cost_before;  // as voxelised anew
      // Undone where it did not help (what collides there is not what a shrink frees).
      if (last[k].scale == glm::vec3(1.f) || last[k].cost_after >= last[k].cost_before) continue;
      // The shrink is the fit's (its box, about its centre in x/z), the settle's move
      // stays its own.
      fits_[n]->box.size.x *= last[k].scale.x;
      fits_[n]->box.size.z *= last[k].scale.z;
      fits_[n]->shrink *= last[k].scale;
      settled_[n]->cost_after = last[k].cost_after;
      refitted(n);
      freed = true;
    }
    if (!freed) break;
  }
}

std::vector<SettleObject> ScenePlacement::settledTowardsAnchors(std::vector<std::size_t>& of) {
  bool any_stuck = false;
  const std::vector<Box> now = settledBoxes(any_stuck);
  of.clear();
  if (!any_stuck) return {};
  std::vector<SettleObject> at = settleObjectsOf(now, of);
  for (std::size_t k = 0; k < at.size(); ++k) {
    const Box& anchor = anchors_[of[k]];
    at[k].preferred = glm::vec2(anchor.position.x - now[of[k]].position.x, anchor.position.z - now[of[k]].position.z);
  }
  return at;
}

// A model that still collides after the shrinks takes the place of fewer collisions
// nearest its anchor within anchor_reach of where it stands, one model at a time, the
// one whose place is nearest first (lastResortMoveOptions): a chair whose back is under
// a table's top goes out from under it, where no step a round frees anything until the
// last.
void ScenePlacement::lastResortMove() {
  std::vector<std::size_t> of;
  std::vector<SettleObject> at = settledTowardsAnchors(of);
  for (std::size_t k = 0; k < at.size(); ++k) at[k].max_move = stuck(of[k]) ? anchor_reach_ : 0.f;
  if (at.empty()) return;
  applyMoves(settleObjects(at, bounds_, structureMeshes(), lastResortMoveOptions(sopt_, anchor_reach_, at.size())),
             of);
}

// A model that still collides after the last resort moves to the free place nearest its
// anchor within twice its way out of the collision (separationReach), one model at a time,
// the one whose free place is nearest first (separationOptions): the box solver's push
// along the least penetration, at the solids, and only where it ends the collision. Deep
// ones are a planner's error of several E (a loveseat pulled into its coffee table, a
// bottle inside a jar); shallow ones are what the bounded passes left (a cabinet's
// corner in a bed, each moved E towards its anchor): a physics engine throws both apart.
void ScenePlacement::separate() {
  std::vector<std::size_t> of;
  std::vector<SettleObject> at = settledTowardsAnchors(of);
  if (at.empty()) return;
  const std::vector<CollisionDepth> depth =
      collisionDepths(at, bounds_, structureMeshes(), sopt_.pitch, sopt_.floor_margin);
  float reach = 0.f;
  for (std::size_t k = 0; k < at.size(); ++k) {
    at[k].max_move = stuck(of[k]) ? separationReach(depth[k], sopt_.pitch) : 0.f;
    reach = std::max(reach, at[k].max_move);
  }
  if (reach == 0.f) return;
  applyMoves(settleObjects(at, bounds_, structureMeshes(), separationOptions(sopt_, reach, at.size())), of);
}

void ScenePlacement::applyMoves(const std::vector<SettleMove>& moves, const std::vector<std::size_t>& of) {
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const std::size_t n = of[k];
    if (!fits_[n] || !settled_[n]) continue;
    settled_[n]->cost_after = moves[k].cost_after;  // what collides now, moved or not
    if (moves[k].translation == glm::vec3(0.f)) continue;
    fits_[n]->box.position += moves[k].translation;
    fits_[n]->move += moves[k].translation;
    refitted(n);
  }
}

}  // namespace voxscene
