// `voxscene retrieve` and `voxscene gt-result` as library calls over result folders
// (docs/formats.md §5: objects.json + layout.vdb).
//
// objects.json is validated with io/result_folder.h (before and after) but edited as
// JSON, not re-serialised from ResultScene, so that keys of other stages (and
// "gt_model_id" of gt-result folders) survive.
#pragma once

#include <filesystem>
#include <string>

#include "voxscene/config.h"
#include "voxscene/io/anchors.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/retrieve/retriever.h"

namespace voxscene {

struct ResultRetrievalStats {
  int objects = 0;     // in objects.json
  int placed = 0;      // status "placed": the ones retrieval fills in
  int retrieved = 0;   // given an asset
  int fallbacks = 0;   // no candidate within t_a: least distorted model
  int no_model = 0;    // no model of the class or a related one in the index: marked rejected
  int clustered = 0;   // took another member's model through style clustering
  int gt_known = 0;    // objects with "gt_model_id"
  int gt_top1 = 0;     // ... whose retrieved model is that one
  double ms_query = 0;     // building the unit shapes of the queries
  double ms_retrieve = 0;  // ranking, clustering, placement
  double ms_fit = 0;       // fitting the chosen models to their voxels
  double ms_settle = 0;    // the bounded settle
  ResultRetrievalStats& operator+=(const ResultRetrievalStats& o);
};

// The counts, the per-object times (ms, over placed objects) and, where objects name
// their true model, the top-1 rate.
Json toJson(const ResultRetrievalStats& s);

// Fills `asset` {model_id, path (absolute), score} and `matrix` (row-major 4x4) of every
// placed object of the result folder `dir` and rewrites objects.json atomically. The
// chamfer method uses each object's `box` (else its anchor) and its voxels in
// layout.vdb (instance id index + 1), and fits the chosen model's box to those voxels
// (opt.fit_to_voxels; recorded as `fit`: {iou, initial_iou, box}); the size method
// uses the anchor. Then the bounded settle (opt.settle; recorded per object as
// `settle`: {translation (metres), scale (per box axis), conflicts_before,
// conflicts_after (solid voxels at the settle pitch)}), already part of `matrix`. Throws IoError naming
// the file when objects.json or layout.vdb is missing, or when a chosen asset's
// raw_model.obj is gone; FormatError naming the file and key for malformed JSON.
ResultRetrievalStats retrieveResultFolder(const std::filesystem::path& dir, const AssetIndex& index,
                                          const ProjectConfig& cfg, const RetrieveOptions& opt);

// Turns a `voxscene voxelize` room folder (grid.vdb + objects.json sidecar) into a
// result folder at `out`: layout.vdb = grid.vdb, box = anchor = the ground-truth box,
// status "placed" (or "empty" for objects without voxels), "gt_model_id" kept. Written
// under a temporary name and renamed into place (an existing `out` is replaced).
// With `anchors` (the scene of an anchors file with the same scene_id, objects in the
// room's order), `anchor` is that noisy anchor instead (what an upstream planner gives
// `--method size`) and the anchors' structure (a shelf's body) is copied; a count or
// category mismatch is a FormatError naming both.
// Returns the number of objects.
int gtResultFromRoomFolder(const std::filesystem::path& room_dir, const std::filesystem::path& out,
                           const AnchorScene* anchors = nullptr);

}  // namespace voxscene
