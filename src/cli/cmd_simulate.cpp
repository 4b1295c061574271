#include <iostream>

#include "cli/command.h"
#include "voxscene/error.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/physics/simulate_job.h"

namespace voxscene::cli {

Action setupSimulate(CLI::App& sub, const CommonOptions& common) {
  struct Args {
    std::vector<std::string> results;
    std::string physics, summary, settled, mesh_dir, future;
    double seconds = 0;
    int jobs = 0;
    bool no_views = false;
  };
  auto a = std::make_shared<Args>();
  sub.add_option("results", a->results, "Result folders, or folders of them (each gets scene.xml and physics.json)")
      ->required();
  sub.add_option("--physics", a->physics, "Physics settings JSON (default configs/physics.json)");
  sub.add_option("--seconds", a->seconds, "Simulated time (default: the settings' seconds, 2)")
      ->check(finiteIn(1e-3, 60));
  sub.add_option("--out", a->summary, "The run's summary JSON to write (scenes, failures, summary)");
  sub.add_option("--write-settled", a->settled,
                 "Folder for a copy of each result folder with the simulated poses (objects.json, scene.glb, views)");
  sub.add_option("--mesh-dir", a->mesh_dir,
                 "Where scene.xml's visual meshes go (MuJoCo-readable OBJ; default <cache>/mjcf-meshes)");
  sub.add_option("--future", a->future,
                 "Ground truth (gt-result folders): the 3D-FUTURE folder whose models stand at the true boxes");
  sub.add_flag("--no-views", a->no_views, "--write-settled: no persp.png / front.png");
  sub.add_option("--jobs", a->jobs, "Scenes simulated at once, one thread each (default: --threads, all cores)")
      ->check(CLI::Range(1, 1024));
  return [a, &common] {
    std::vector<std::filesystem::path> inputs(a->results.begin(), a->results.end());
    if (!a->future.empty()) inputs.push_back(a->future);
    if (!a->summary.empty()) guardOutput(a->summary, OutputKind::kMetrics, inputs);
    if (!a->settled.empty()) guardOutput(a->settled, OutputKind::kResults, inputs, "--write-settled");
    SimulateJobOptions opt;
    opt.results.assign(a->results.begin(), a->results.end());
    opt.settings = loadPhysicsSettings(a->physics);
    if (a->seconds > 0) opt.settings.seconds = a->seconds;
    opt.summary = a->summary;
    opt.settled = a->settled;
    opt.mesh_dir = a->mesh_dir;
    opt.future = a->future;
    opt.views = !a->no_views;
    opt.threads = common.threads;
    opt.jobs = a->jobs > 0 ? a->jobs : common.threads;
    const Json out = runSimulateJob(opt);
    std::cout << Json{{"summary", out["summary"]}, {"failures", out["failures"]}, {"out", a->summary}}.dump() << "\n";
    if (!out["failures"].empty())
      throw Error("simulate: " + std::to_string(out["failures"].size()) + " of " +
                  std::to_string(out["failures"].size() + out["scenes"].size()) + " scenes failed (above)");
  };
}

}  // namespace voxscene::cli
