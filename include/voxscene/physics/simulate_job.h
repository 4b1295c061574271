// `voxscene simulate`: every result folder under the given roots settled under gravity
// in MuJoCo. Each folder gets scene.xml (the MJCF that was simulated) and physics.json,
// recorded in its manifest as the stage "physics"; the run's summary is returned (and
// written to `summary` when given); `settled` receives each folder again with the
// simulated poses (docs/formats.md §5c).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/io/json_fwd.h"
#include "voxscene/physics/physics_settings.h"

namespace voxscene {

struct SimulateJobOptions {
  std::vector<std::filesystem::path> results;  // result folders or folders of them
  PhysicsSettings settings;
  std::filesystem::path summary;    // JSON of the run (empty: none)
  std::filesystem::path settled;    // folder for the settled copies (empty: none)
  std::filesystem::path mesh_dir;   // the MJCF visuals (empty: <cache>/mjcf-meshes)
  std::filesystem::path future;     // ground truth: the 3D-FUTURE folder of the true models
  bool views = true;                // the settled copies' persp.png (shelves front.png)
  int threads = 0;                  // for the views
  int jobs = 0;                     // scenes simulated at once (0: one a core); each on one thread
};

// {"scenes": [summary of each], "failures": [{"folder", "error"}], "summary": {pooled}},
// the scenes in the order of `results`, whatever `jobs`.
// Throws Error before anything is written where the build has no MuJoCo; a scene that
// fails is in "failures" (the caller exits 1).
Json runSimulateJob(const SimulateJobOptions& opt);

}  // namespace voxscene
