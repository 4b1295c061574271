// `voxscene evaluate` as a library call: the paper's geometric metrics over result
// folders (docs/formats.md §5) whose objects carry a retrieved asset and matrix.
//
// Per scene: the placed objects' CAD meshes (asset.path through matrix, room frame)
// voxelised as solids at pitch s_e (0.02 m rooms, 0.012 shelves), then
//  - rooms (geometry_metrics.h): I_p and OR over all objects, R_o and R_vo against the
//    floor polygon dilated by η = 0.02 m;
//  - shelves (shelf_metrics.h): R_o against the shelf volume with the front-opening
//    exemption, R_s (shelf collision), R_f (floating), and I_p, OR over the contained
//    objects only;
//  - with `gt` (gt_metrics.h): gt_iou, gt_top1, gt_centre_error, gt_size_error against the
//    ground-truth result folder of the same scene_id;
//  - with `llm_bundle` (llm_bundle.h): the LLM assessment bundle of every shelf scene.
// I_p and OR are printed × 10³, as the paper's tables print them. Summary: the mean over
// scenes of each per-scene metric (R_o over the scenes of either kind, R_vo over rooms,
// R_s and R_f over shelves), the GT metrics pooled over all compared objects, and CD
// over all scenes:
//   CD = Σ_c (n_c / N) · (u_c / n_c) = (Σ_c u_c) / N,
// with n_c the placed instances of class c, u_c the distinct CAD models among them and
// N = Σ_c n_c: the class-frequency-weighted utilisation of unique models.
//  - over all scenes (distribution_metrics.h): KL of the class frequencies against the
//    GT folders (with `gt`), FID and KID of the top-down renders (with an Inception
//    TorchScript file).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voxscene/eval/distribution_metrics.h"
#include "voxscene/eval/gt_metrics.h"
#include "voxscene/eval/llm_bundle.h"
#include "voxscene/eval/shelf_metrics.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

struct EvaluateOptions {
  std::filesystem::path results;  // a result folder, or a folder of them up to 3 levels deep (findResultFolders)
  float pitch = 0.f;              // s_e, metres; 0 = 0.02 (rooms) / 0.012 (shelves)
  // Where the lattice's voxel (0, 0, 0) has its low corner (room frame, metres): another
  // scorer's phase, for every metric. Contact that shares no voxel at one phase may
  // share one at another.
  glm::vec3 lattice_origin{0.f};
  float eta = 0.02f;              // floor tolerance, metres (rooms)
  ShelfMetricOptions shelf;       // margins and tolerances of the shelf metrics
  // Ground truth: a GT result folder or a folder of them, matched by scene_id; empty: none.
  std::filesystem::path gt;
  // 3D-FUTURE folder for the true meshes of GT folders that name them only by
  // gt_model_id (gt_metrics.h, rule 2); empty: none.
  std::filesystem::path future;
  // LLM assessment bundles of the shelf scenes are written here; empty: none.
  std::filesystem::path llm_bundle;
  LlmBundleOptions bundle;
  // KL (with `gt`), FID and KID (with an Inception file): distribution_metrics.h.
  DistributionOptions distribution;
  int threads = 0;
};

struct SceneMetrics {
  std::string scene_id, room_type;
  int objects = 0, placed = 0, evaluated = 0;  // evaluated: placed with an asset mesh
  double I_p = 0, OR = 0;                      // × 10³ (shelves: over the contained objects)
  double R_o = 0, R_vo = 0;                    // R_vo rooms only
  double R_s = 0, R_f = 0;                     // shelves only
  int contained = 0, spilled = 0;              // shelves: not out; out only through the opening
  std::optional<GtMetrics> gt;                 // with EvaluateOptions::gt and a GT folder for the scene
  std::string llm_bundle;                      // the scene's bundle folder, where written
};

// A scene, or one stage of it, that could not be scored.
struct EvaluateFailure {
  std::string folder;
  std::string stage;  // "scene" (left out of every mean), "ground truth", "llm bundle"
  std::string error;
};

struct EvaluateResult {
  std::vector<SceneMetrics> scenes;      // the scored scenes
  std::vector<EvaluateFailure> failures;
  Json summary;
  // How it was scored (docs/formats.md §6): the binary's version and every option.
  Json provenance;
  Json toJson() const;  // {"scenes": [...], "failures": [...], "summary": {...}, "provenance": {...}}
};

// Throws IoError when `results` (or `gt`) holds no objects.json. A scene that cannot be
// read, or has nothing to score (no placed object with a retrieved model), is logged,
// listed in `failures` and left out of the means; a scene without ground truth is
// counted in summary.gt_missing; one whose ground truth or bundle fails is kept and
// listed too. The summary says over how many scenes and objects it averages; its means
// are null when no scene was scored (never the 0 of a perfect scene).
EvaluateResult evaluateResults(const EvaluateOptions& opt);

}  // namespace voxscene
