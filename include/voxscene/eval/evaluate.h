// `voxscene evaluate` as a library call: the paper's geometric metrics over result
// folders (FORMATS.md §5) whose objects carry a retrieved asset and matrix.
//
// Per scene: the placed objects' CAD meshes (asset.path through matrix, room frame)
// voxelised as solids at pitch s_e (0.02 m rooms, 0.012 m shelves), then
// I_p and OR (× 10³, as the paper's tables print them), R_o and R_vo (rooms: against
// the floor polygon dilated by η = 0.02 m). Summary: the mean over scenes of each
// per-scene metric, and CD over all scenes:
//   CD = Σ_c (n_c / N) · (u_c / n_c) = (Σ_c u_c) / N,
// with n_c the placed instances of class c, u_c the distinct CAD models among them and
// N = Σ_c n_c: the class-frequency-weighted utilisation of unique models.
// Not yet here: the shelf metrics (R_s, R_f), FID/KID/KL and the ground-truth metrics.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/io/json_io.h"

namespace voxscene {

struct EvaluateOptions {
  std::filesystem::path results;  // a result folder, or a folder of them
  float pitch = 0.f;              // s_e, metres; 0 = 0.02 (rooms) / 0.012 (shelves)
  float eta = 0.02f;              // floor tolerance, metres
  int threads = 0;
};

struct SceneMetrics {
  std::string scene_id, room_type;
  int objects = 0, placed = 0, evaluated = 0;  // evaluated: placed with an asset mesh
  double I_p = 0, OR = 0;                      // × 10³
  double R_o = 0, R_vo = 0;                    // rooms only
};

struct EvaluateResult {
  std::vector<SceneMetrics> scenes;
  Json summary;
  Json toJson() const;  // {"scenes": [...], "summary": {...}}
};

// Throws IoError when `results` holds no objects.json; a scene that cannot be read is
// logged and left out (counted in summary.failed).
EvaluateResult evaluateResults(const EvaluateOptions& opt);

}  // namespace voxscene
