#include "voxscene/physics/simulate_job.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/result_manifest.h"
#include "voxscene/io/scene_export.h"
#include "voxscene/physics/mjcf_export.h"
#include "voxscene/physics/simulation.h"
#include "voxscene/render/result_views.h"
#include "voxscene/util/cores.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

// What simulate adds to a result folder; a settled copy leaves them out.
bool isPhysicsFile(const std::string& name) { return name == "scene.xml" || name == "physics.json"; }

// The folder `dir` again, in `dest`, with every simulated object's matrix moved by its
// body's motion (T_end * T_start^-1 * matrix): objects.json, scene.glb and the views are
// new, layout.vdb and topdown.png stay those of the generation.
void writeSettledCopy(const fs::path& dir, const fs::path& dest, const SceneSimulation& sim, const Json& physics,
                      const SimulateJobOptions& opt) {
  Json objects = readJsonFile(dir / "objects.json");
  const ResultScene scene = resultSceneFromJson(objects, (dir / "objects.json").string());
  for (const ObjectMotion& m : sim.objects) {
    if (m.fixed) continue;
    auto frame = [](const glm::mat3& turn, const glm::vec3& at) {
      glm::mat4 t(turn);
      t[3] = glm::vec4(at, 1.f);
      return t;
    };
    const glm::mat4 motion = frame(m.end_turn, m.end) * glm::inverse(frame(m.start_turn, m.start));
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      if (scene.objects[i].index != m.index || !scene.objects[i].matrix) continue;
      glm::mat4 moved = motion * *scene.objects[i].matrix;
      moved[0][3] = moved[1][3] = moved[2][3] = 0.f;  // exactly affine again (the inverse rounds)
      moved[3][3] = 1.f;
      objects["objects"][i]["matrix"] = matrixToJson(moved);
    }
  }
  // Paths that stay valid from the copy's folder: every asset's (a fixed lamp's too) and
  // the structure's.
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].asset)
      objects["objects"][i]["asset"]["path"] = resolveResultPath(dir / "objects.json", scene.objects[i].asset->path).string();
  for (std::size_t i = 0; i < scene.structure.size(); ++i)
    if (!scene.structure[i].mesh.empty())
      objects["structure"][i]["mesh"] = resolveResultPath(dir / "objects.json", scene.structure[i].mesh).string();
  if (!objects.contains("provenance") || !objects["provenance"].is_object()) objects["provenance"] = Json::object();
  objects["provenance"]["simulate"] = {{"voxscene", VOXSCENE_VERSION},
                                       {"engine", physicsEngineVersion()},
                                       {"seconds", sim.simulated_s},
                                       {"source", fs::absolute(dir).lexically_normal().string()}};
  writeFolderAtomically(dest, [&](const fs::path& staged) {
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (!e.is_regular_file() || isTemporaryName(name) || isPhysicsFile(name) || name == "manifest.json" ||
          name == "objects.json" || name == "scene.glb" || name == "persp.png" || name == "front.png")
        continue;
      fs::copy_file(e.path(), staged / name);
    }
    resultSceneFromJson(objects, (dest / "objects.json").string());
    writeJsonFileAtomic(staged / "objects.json", objects);
    writeJsonFileAtomic(staged / "physics.json", physics);
    // The stages the copy has done, from what it holds (the source's manifest may be
    // from an older version).
    std::vector<std::string> kept;
    if (fs::exists(staged / "layout.vdb")) kept.push_back(kStageGenerated);
    if (fs::exists(staged / "topdown.png")) kept.push_back(kStageRendered);
    const bool retrieved = std::any_of(scene.objects.begin(), scene.objects.end(),
                                       [](const ResultObject& o) { return o.asset.has_value(); });
    if (retrieved) {
      exportSceneGlb(staged);
      kept.push_back(kStageRetrieved);
      if (opt.views) {
        writeResultViews(staged, 512, opt.threads);
        kept.push_back(kStageViews);
      }
    }
    writeResultManifest(staged, kept);
  });
}

// The run as one scene of every scene's objects, summarised like each.
struct Pooled {
  int scenes = 0;
  double scene_s_sum = 0, scene_s_max = 0;
  SceneSimulation all;

  void add(const SceneSimulation& s, double scene_s) {
    ++scenes;
    all.objects.insert(all.objects.end(), s.objects.begin(), s.objects.end());
    all.skipped += s.skipped;
    scene_s_sum += scene_s;
    scene_s_max = std::max(scene_s_max, scene_s);
  }
  Json toJson() {
    summarise(all);
    return {{"scenes", scenes},
            {"free_objects", all.free_objects},
            {"stable_share", all.stable_share},
            {"floating_share", all.floating_share},
            {"mean_move", all.mean_move},
            {"max_move", all.max_move},
            {"verdicts", verdictCounts(all.objects)},
            {"skipped", all.skipped},
            {"mean_scene_s", scenes ? scene_s_sum / scenes : 0.0},
            {"max_scene_s", scene_s_max}};
  }
};

}  // namespace

namespace {

// One folder simulated: its summary line, or the error that stopped it.
struct FolderRun {
  std::optional<SceneSimulation> sim;
  Json line;
  double scene_s = 0;
  std::string error;
};

FolderRun simulateFolder(const fs::path& dir, const SimulateJobOptions& opt, const FutureDatabase* future) {
  FolderRun run;
  const auto t0 = std::chrono::steady_clock::now();
  const ManifestCheck before = verifyResultManifest(dir);
  const PhysicsScene scene = buildPhysicsScene(dir, opt.settings, future);
  const auto t1 = std::chrono::steady_clock::now();
  const fs::path xml = writeSceneMjcf(dir, scene, opt.settings, opt.mesh_dir);
  const auto t2 = std::chrono::steady_clock::now();
  SceneSimulation sim = simulateScene(xml, scene, opt.settings);
  spdlog::debug("simulate {}: bodies {:.2f} s, scene.xml {:.2f} s, MuJoCo {:.2f} s", scene.scene_id,
                std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(),
                sim.wall_s);
  const Json physics = toJson(sim, opt.settings);
  writeJsonFileAtomic(dir / "physics.json", physics);
  if (before.ok) {
    std::vector<std::string> stages = before.stages;
    stages.push_back(kStagePhysics);
    writeResultManifest(dir, stages);
  } else {
    spdlog::warn("{}: its manifest did not match before ({}); left as it was", dir.string(), before.detail);
  }
  if (!opt.settled.empty()) writeSettledCopy(dir, opt.settled / scene.scene_id, sim, physics, opt);
  run.scene_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.line = physics["summary"];
  run.line["scene_s"] = run.scene_s;
  run.line["folder"] = dir.string();
  run.line["scene_id"] = sim.scene_id;
  run.line["room_type"] = sim.room_type;
  spdlog::info("simulate {}: {}/{} stable, mean move {:.3f} m, {:.2f} s", sim.scene_id, sim.stable, sim.free_objects,
               sim.mean_move, run.scene_s);
  run.sim = std::move(sim);
  return run;
}

}  // namespace

Json runSimulateJob(const SimulateJobOptions& opt) {
  requirePhysicsEngine();  // before anything is written
  std::vector<fs::path> folders;
  for (const auto& root : opt.results)
    for (const auto& f : findResultFolders(root)) folders.push_back(f);
  std::optional<FutureDatabase> future;
  if (!opt.future.empty()) future = FutureDatabase::open(opt.future);
  const auto t0 = std::chrono::steady_clock::now();
  // Scenes are independent (a model and its data each): `jobs` of them at once.
  std::vector<FolderRun> runs(folders.size());
  const int jobs = std::max(1, std::min(threadsOr(opt.jobs), static_cast<int>(folders.size())));
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), folders.size(), [&](std::size_t i) {
      try {
        runs[i] = simulateFolder(folders[i], opt, future ? &*future : nullptr);
      } catch (const Error& e) {
        if (folders.size() == 1) throw;
        spdlog::error("{}", e.what());
        runs[i].error = e.what();
      }
    });
  });
  Json scenes = Json::array(), failures = Json::array();
  Pooled pooled;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    if (!runs[i].sim) {
      failures.push_back({{"folder", folders[i].string()}, {"error", runs[i].error}});
      continue;
    }
    scenes.push_back(runs[i].line);
    pooled.add(*runs[i].sim, runs[i].scene_s);
  }
  Json summary = pooled.toJson();
  summary["jobs"] = jobs;
  summary["run_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json out = {{"scenes", scenes}, {"failures", failures}, {"summary", summary},
              {"engine", physicsEngineVersion()}, {"settings", toJson(opt.settings)}};
  if (!opt.summary.empty()) writeJsonFileAtomic(opt.summary, out);
  return out;
}

}  // namespace voxscene
