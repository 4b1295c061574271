#include "voxscene/generate/generate_job.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/io/result_manifest.h"
#include "voxscene/model/model_package.h"
#include "voxscene/render/image.h"
#include "voxscene/render/render_scene.h"
#include "voxscene/render/renderer.h"
#include "voxscene/render/result_views.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/retrieve/result_retrieval.h"
#include "voxscene/util/failpoint.h"
#include "voxscene/util/checksum.h"
#include "voxscene/util/progress.h"
#include "voxscene/voxel/vdb_io.h"

namespace voxscene {

namespace fs = std::filesystem;

void writeGeneratedScene(const GeneratedScene& gs, const fs::path& dir) {
  writeFolderAtomically(dir, [&](const fs::path& tmp) {
    writeResultObjects(tmp / "objects.json", gs.result);
    writeInstanceGridVdb(tmp / "layout.vdb", gs.grid,
                         {{"scene_id", gs.result.scene_id}, {"room_type", gs.result.room_type}});
    RenderOptions ro = defaultRenderOptions();
    writePng(tmp / "topdown.png", renderTop(renderSceneFromGrid(gs.grid), ro));
    failpoint("generate-before-manifest");
    writeResultManifest(tmp, {kStageGenerated, kStageRendered});
  });
}

bool retrieves(const GenerateJobOptions& opt) { return !opt.retrieve_index.empty() || opt.cad.has_value(); }

std::vector<std::string> requiredStages(const GenerateJobOptions& opt) {
  std::vector<std::string> stages = {kStageGenerated, kStageRendered};
  if (retrieves(opt)) stages.push_back(kStageRetrieved);
  if (retrieves(opt) && opt.views) stages.push_back(kStageViews);
  return stages;
}

namespace {

// How the scenes of one model are generated: objects.json's "provenance.generate"
// (docs/formats.md §5), the settings in force (the model's defaults resolved).
Json generateRecord(const fs::path& model_path, const LdmRun& run, const GenerateJobOptions& opt) {
  const ModelFiles files = resolveModelFiles(model_path, opt.vqvae);
  Json model = {{"path", fs::absolute(model_path).lexically_normal().string()}, {"ldm_sha256", sha256File(files.ldm)}};
  if (!files.vqvae.empty()) model["vqvae_sha256"] = sha256File(files.vqvae);
  const GenerateOptions& g = opt.generate;
  const LdmConfig& lc = run.config.ldm;
  return {{"voxscene", VOXSCENE_VERSION},
          {"generator", opt.learned ? "ldm" : "anchor-box"},
          {"model", model},
          {"sampler", samplerName(opt.sampler.value_or(lc.sampler))},
          {"steps", opt.steps > 0 ? opt.steps : lc.sample_steps},
          {"order", toString(g.order)},
          {"attempts", g.attempts},
          {"min_inside", g.min_inside},
          {"anchor_fallback", g.anchor_fallback},
          {"pull_inside", g.pull_inside},
          {"pull_square_deg", g.pull_square_deg},
          {"seed", g.seed},
          {"batch_scenes", opt.batch_scenes}};
}

// Retrieval, then the views of the placed models, recorded in the manifest (written last).
void finishResultFolder(const fs::path& dir, const AssetIndex& index, const ProjectConfig& cfg,
                        const GenerateJobOptions& opt) {
  retrieveResultFolder(dir, index, cfg, opt.retrieve);
  if (!opt.views) return;
  writeResultViews(dir);
  writeResultManifest(dir, requiredStages(opt));  // every stage of this job is now done
}

}  // namespace

std::vector<std::size_t> shardScenes(std::size_t n, int index, int count) {
  if (count < 1 || index < 0 || index >= count)
    throw ConfigError("shard " + std::to_string(index) + "/" + std::to_string(count) + ": needs 0 <= i < n");
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(index); i < n; i += static_cast<std::size_t>(count)) out.push_back(i);
  return out;
}

std::pair<int, int> parseShard(const std::string& s, const std::string& where) {
  const auto slash = s.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t a = 0, b = 0;
      const int i = std::stoi(s.substr(0, slash), &a), n = std::stoi(s.substr(slash + 1), &b);
      if (a == slash && b == s.size() - slash - 1 && n >= 1 && i >= 0 && i < n) return {i, n};
    }
  } catch (const std::exception&) {
  }
  throw ConfigError(where + " '" + s + "': expected i/n with 0 <= i < n (e.g. 0/4)");
}

// Generates scenes[todo] with one model, adding to `res` and `object_seconds`.
void generateWith(const fs::path& model_path, const std::vector<AnchorScene>& scenes,
                  const std::vector<std::size_t>& todo, const GenerateJobOptions& opt, GenerateJobResult& res,
                  double& object_seconds) {
  const int jobs = std::max(1, std::min<int>(opt.jobs, static_cast<int>(todo.size())));
  // One model per worker: no state is shared between concurrent samplers.
  std::vector<std::unique_ptr<LdmRun>> runs;
  for (int j = 0; j < jobs; ++j) runs.push_back(std::make_unique<LdmRun>(LdmRun::load(model_path, opt.vqvae, opt.device)));
  std::unique_ptr<AssetIndex> index;
  const ProjectConfig& cfg = runs.front()->config;
  if (!opt.retrieve_index.empty()) {
    index = std::make_unique<AssetIndex>(AssetIndex::load(opt.retrieve_index, cfg));
    res.index = opt.retrieve_index;
  } else if (opt.cad) {
    index = std::make_unique<AssetIndex>(loadCadIndex(ensureCadFolder(*opt.cad), cfg, *opt.cad, &res.index));
  }
  const Json record = generateRecord(model_path, *runs.front(), opt);
  fs::create_directories(opt.out);
  Progress progress("generate scenes (" + model_path.filename().string() + ")", todo.size(), 5.0);
  std::mutex mu;  // results, retrieval, first error
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  auto worker = [&](int j) {
    const LdmGenerator ldm(*runs[static_cast<std::size_t>(j)], opt.sampler, opt.steps);
    const AnchorBoxGenerator anchor_boxes(ldm);
    const ObjectGenerator& model = opt.learned ? static_cast<const ObjectGenerator&>(ldm) : anchor_boxes;
    // A worker takes batch_scenes scenes at a time and generates them in lockstep.
    const std::size_t batch = static_cast<std::size_t>(std::max(1, opt.batch_scenes));
    for (std::size_t t = next.fetch_add(batch); t < todo.size(); t = next.fetch_add(batch)) {
      try {
        std::vector<const AnchorScene*> group;
        for (std::size_t u = t; u < std::min(todo.size(), t + batch); ++u) group.push_back(&scenes[todo[u]]);
        std::vector<GeneratedScene> generated = generateScenes(group, model, opt.generate);
        for (std::size_t u = 0; u < group.size(); ++u) {
          const AnchorScene& scene = *group[u];
          GeneratedScene& g = generated[u];
          g.result.provenance = Json{{"generate", record}};
          const fs::path dir = opt.out / scene.scene_id;
          writeGeneratedScene(g, dir);
          failpoint("generate-after-scene");
          std::lock_guard<std::mutex> lock(mu);
          if (index) finishResultFolder(dir, *index, cfg, opt);
          ++res.generated;
          res.objects += scene.objects.size() + scene.dropped.size();
          res.placed += g.placed;
          res.empty += g.empty;
          res.rejected += g.rejected;
          res.resampled += g.resampled;
          res.from_anchor += static_cast<std::size_t>(g.from_anchor);
          res.dropped += static_cast<std::size_t>(g.dropped);
          object_seconds += g.seconds;
          progress.step();
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = todo.size();  // the others stop after their scenes
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker, j);
  worker(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  progress.done();
}

GenerateJobResult runGenerateJob(const std::vector<AnchorScene>& scenes, const GenerateJobOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  requireUniqueSceneIds(scenes, "anchors");  // the readers check too; this for callers of the library
  const std::vector<std::size_t> mine = shardScenes(scenes.size(), opt.shard_index, opt.shard_count);
  GenerateJobResult res;
  res.scenes = mine.size();
  if (opt.retrieve_index.empty() && opt.cad) (void)ensureCadFolder(*opt.cad);  // a missing catalog: before any work
  // Resume: what an interrupted run left is cleaned; a complete result folder is kept,
  // a broken one redone; a folder that is not a result folder is never replaced.
  std::vector<std::string> mine_ids;
  for (std::size_t i : mine) mine_ids.push_back(scenes[i].scene_id);
  if (const std::size_t stale = removeStaleTemporaries(opt.out, mine_ids))
    spdlog::info("generate: removed {} temporaries of an interrupted run in {}", stale, opt.out.string());
  std::vector<std::size_t> todo;
  for (std::size_t i : mine) {
    const fs::path dir = opt.out / scenes[i].scene_id;
    const ResultFolderCheck found = inspectResultFolder(dir, scenes[i].scene_id, requiredStages(opt));
    if (found.state == ResultFolderState::kForeign)
      throw IoError(dir.string() + " " + found.detail +
                    "; move it away (generate replaces result folders only, not with --overwrite either)");
    if (!opt.overwrite && found.state == ResultFolderState::kComplete) {
      ++res.skipped;
      continue;
    }
    if (!opt.overwrite && found.state == ResultFolderState::kBroken)
      spdlog::warn("{}: an incomplete result ({}); generating it again", dir.string(), found.detail);
    todo.push_back(i);
  }
  if (res.skipped) spdlog::info("generate: {} scenes already done in {} (overwrite redoes them)", res.skipped,
                                opt.out.string());
  if (todo.empty()) return res;
  double object_seconds = 0;
  if (!opt.model.empty()) {
    generateWith(opt.model, scenes, todo, opt, res, object_seconds);
  } else {
    // No --model: each room type's shipped package (data/models).
    std::map<fs::path, std::vector<std::size_t>> by_model;
    for (std::size_t i : todo) by_model[defaultModelFor(scenes[i].room_type, opt.models_dir)].push_back(i);
    for (const auto& [model, idx] : by_model) {
      spdlog::info("generate: {} scenes with the shipped model {}", idx.size(), model.string());
      generateWith(model, scenes, idx, opt, res, object_seconds);
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t sampled = res.objects - res.dropped;  // the dropped cost no time
  res.seconds_per_object = sampled ? object_seconds / sampled : 0;
  res.seconds_per_scene = res.generated ? object_seconds / res.generated : 0;
  res.wall_seconds_per_object = sampled ? res.seconds / sampled : 0;
  return res;
}

Json toJson(const GenerateJobResult& r) {
  return Json{{"scenes", r.scenes},
              {"generated", r.generated},
              {"skipped", r.skipped},
              {"index", r.index.string()},
              {"objects", r.objects},
              {"placed", r.placed},
              {"empty", r.empty},
              {"rejected", r.rejected},
              {"resampled", r.resampled},
              {"from_anchor", r.from_anchor},
              {"dropped", r.dropped},
              {"seconds", r.seconds},
              {"seconds_per_object", r.seconds_per_object},
              {"seconds_per_scene", r.seconds_per_scene},
              {"wall_seconds_per_object", r.wall_seconds_per_object}};
}

}  // namespace voxscene
