// CAD retrieval for generated (or ground-truth) voxel objects (Method, "Anisotropy
// Asset Retrieval" and "Style Clustering").
//
// Per object: its voxels are resampled into the canonical unit space of its box
// (inverse yaw, then the box's half extents scaled per axis onto the unit cube, K_A^3
// cells: queryShapeFromGrid). Candidates are the index's assets of the object's class
// for the room type. A candidate is discarded when fitting it to the box would distort
// it more than t_a (anisotropy() below); the rest are ranked by the Soft Chamfer Score.
// When no candidate survives the threshold the least distorted one is used, with a
// warning: an object always gets a model when its class has any.
//
// Style clustering: within a class, two objects are connected when the occupancy IoU of
// their unit shapes exceeds t_IoU and every axis-wise ratio of their box sizes is within
// t_s; each connected component takes the top-1 model of its best-scoring member.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/config.h"
#include "voxscene/geometry/box.h"
#include "voxscene/retrieve/anchor_trust.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/retrieve/soft_chamfer.h"
#include "voxscene/voxel/instance_grid.h"

namespace voxscene {

// The distortion of scaling an asset of half extents `asset_half` to `box_half`
// (both metres, canonical axes): with f_a = box_half[a] / asset_half[a],
// max_a f_a / min_a f_a. 1 for any uniform scaling; 2 when one axis must stretch twice
// as much as another. Half extents below 1 mm count as 1 mm.
float anisotropy(const glm::vec3& box_half, const glm::vec3& asset_half);

// Unit shape of instance `id` of `grid` inside `box` (room frame): cell (x,y,z) is
// occupied when the room voxel containing the room-frame image of its centre,
// box.toWorld(((x,y,z) + 0.5) / K * 2 - 1) * box.size), holds `id`.
UnitShape queryShapeFromGrid(const InstanceGrid& grid, std::int32_t id, const Box& box, int resolution);

// Raw model vertices -> room frame: scales the asset's bounding box onto `box`
// (per axis), rotates by box.angle, centres at box.position.
glm::mat4 placementMatrix(const IndexedAsset& asset, const Box& box);

enum class RetrievalMethod { kChamfer, kSize };

struct RetrievalObject {
  std::string category;  // class of the room type's vocabulary
  Box box;               // room frame: the target of scaling and placement
  UnitShape shape;       // queryShapeFromGrid (may be empty: then ranked by size)
};

struct RankedCandidate {
  int asset = -1;         // index into AssetIndex::assets()
  double score = 0.0;     // Soft Chamfer Score (kSize: -L2 distance of half sizes)
  float anisotropy = 1.f;
};

struct Placement {
  int asset = -1;                    // -1: no model of the class or of a related one
  std::string model_class;           // set when the model is of another class (substituteClass)
  double score = 0.0;                // S of this object against the chosen model
  bool fallback = false;             // no candidate passed t_a: least distorted one
  int cluster = -1;                  // style cluster (index of its representative), or -1
  std::vector<RankedCandidate> top;  // up to top_k, best first
  glm::mat4 matrix{1.f};             // placementMatrix(chosen, box)
};

struct RetrieveOptions {
  RetrievalMethod method = RetrievalMethod::kChamfer;
  DistanceBackend backend = DistanceBackend::kDistanceTransform;
  bool style_cluster = true;  // only with kChamfer
  bool export_glb = true;     // result folders: write scene.glb after retrieval
  // Among the top-k, the model whose placed mesh collides least with what is already
  // placed (retrieve/collision_aware.h); solids at `collision_pitch` metres.
  bool collision_aware = false;
  float collision_pitch = 0.04f;
  // kChamfer on result folders: the chosen model's box fitted to the object's voxels
  // (retrieve/voxel_fit.h) instead of stretched to their bounding box.
  bool fit_to_voxels = true;
  // ... trying the anchor's box first and keeping it where it is free (voxel_fit.h).
  bool anchor_first = true;
  // ... in a scene whose anchors crowd each other, from their separation moved towards
  // the voxels (retrieve/anchor_trust.h); kAnchors: always from the anchors as given,
  // kSolved: always from the separation.
  AnchorStartMode anchor_starts = AnchorStartMode::kAuto;
  AnchorTrustOptions anchor_trust{};
  // Result folders: the bounded final settle of the placed models (retrieve/settle.h);
  // max_move <= 0 means one layout voxel, pitch <= 0 the evaluation's 2 cm (shelves 1 cm,
  // one layout voxel: at their evaluation's 1.2 cm a step would pass the bound). Off
  // for the size method unless `settle_size` (the planners' baseline).
  bool settle = true;
  bool settle_size = false;
  float settle_max_move = 0.f;
  float settle_max_shrink = 0.05f;
  float settle_pitch = 0.f;
  bool settle_contact_ok = false;  // SettleOptions::contact_ok
  float settle_max_turn_deg = 10.f;
  // ... then the last resort: a fitted model at its planner's size that still collides is
  // shrunk in x/z where it stands, as far as that is worth the solid it gives up, to at
  // most 1/max_grow of its extent (lastResortOptions; recorded as objects.json's
  // fit.shrink), and one that still collides then moves to the place of fewer
  // collisions nearest its anchor within E layout voxels (lastResortMoveOptions;
  // fit.move).
  bool last_resort = true;
  // ... and what still collides more deeply than that move's reach moves to the free
  // place nearest its anchor within the depth of its collision (collisionDepths,
  // separationOptions; fit.move too).
  bool separate = true;

  // Every field once, by the name objects.json's provenance records it under.
  template <class V>
  void visit(V& v) {
    v("method", method);
    v("distance", backend);
    v("style_cluster", style_cluster);
    v("export_glb", export_glb);
    v("collision_aware", collision_aware);
    v("collision_pitch", collision_pitch);
    v("fit_to_voxels", fit_to_voxels);
    v("anchor_first", anchor_first);
    v("anchor_starts", anchor_starts);
    v("anchor_untrusted", anchor_trust.untrusted);
    v("anchor_voxel_weight", anchor_trust.voxel_weight);
    v("anchor_max_solver_move", anchor_trust.max_solver_move);
    v("settle", settle);
    v("settle_size", settle_size);
    v("settle_max_move", settle_max_move);
    v("settle_max_shrink", settle_max_shrink);
    v("settle_pitch", settle_pitch);
    v("settle_contact_ok", settle_contact_ok);
    v("settle_max_turn_deg", settle_max_turn_deg);
    v("last_resort", last_resort);
    v("separate", separate);
  }
};

// "chamfer" | "size", "edt" | "flann" (the flags' and the config's names); ConfigError
// naming `where` otherwise.
RetrievalMethod parseRetrievalMethod(const std::string& s, const std::string& where);
DistanceBackend parseDistanceBackend(const std::string& s, const std::string& where);

// The options as {"options": every field, "non_default": the names of those that differ
// from a default-constructed RetrieveOptions} (the provenance of a retrieval).
Json retrieveOptionsRecord(const RetrieveOptions& opt);
// Sets the options a config file's "placement" section names (by the names of visit)
// except those in `keep` (given by flag: a flag wins over the file). ConfigError naming
// `where` and the key for an unknown key or a value of the wrong type.
void applyPlacementConfig(const Json& section, const std::string& where, const std::set<std::string>& keep,
                          RetrieveOptions& opt);

// Thread-safety: no state changes after construction; const methods may be called from
// several threads at once (each call works on its own buffers).
class Retriever {
 public:
  // `index` must outlive the retriever. Throws ConfigError when the index's resolution
  // differs from cfg.asset_resolution.
  Retriever(const AssetIndex& index, std::string room_type, const RetrieveConfig& cfg);

  const AssetIndex& index() const { return index_; }
  // Indices of the assets of a class for this room type (empty if none).
  const std::vector<int>& candidates(const std::string& cls) const;

  // Candidates of `cls` that pass t_a for `box_half`, ranked by S (best first, ties by
  // asset order); when none pass, the least distorted one alone with *fallback = true.
  // kDistanceTransform returns at least the exact top_k (topSoftChamfer: candidates
  // whose upper bound cannot reach it are left out); kKdTree scores every candidate.
  std::vector<RankedCandidate> rank(const UnitShape& query, const std::string& cls, const glm::vec3& box_half,
                                    DistanceBackend backend = DistanceBackend::kDistanceTransform,
                                    bool* fallback = nullptr) const;
  // For a class with no model here (a planner's "dressing_chair"): the class with models
  // that shares the most '_'-separated words with it ("dining_chair"), ties broken by the
  // mean half size of its models nearest to `box_half`; empty when no word is shared.
  std::string substituteClass(const std::string& cls, const glm::vec3& box_half) const;

  // The baseline: the candidate whose half size is nearest to `box_half` in L2.
  std::vector<RankedCandidate> rankBySize(const std::string& cls, const glm::vec3& box_half) const;

  // Retrieval for every object of a scene, with style clustering when asked.
  std::vector<Placement> retrieve(const std::vector<RetrievalObject>& objects, const RetrieveOptions& opt) const;

  // Style clusters: per object the index of its component's first member, or -1 for
  // objects of classes with no candidate. Exposed for tests.
  std::vector<int> styleComponents(const std::vector<RetrievalObject>& objects) const;

 private:
  const AssetIndex& index_;
  std::string room_type_;
  RetrieveConfig cfg_;
  GaussianTable table_;
  std::map<std::string, std::vector<int>> by_class_;
};

}  // namespace voxscene
