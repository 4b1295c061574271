// `voxscene generate`: anchors (native or an upstream planner's format) -> one result
// folder per scene (docs/formats.md §5), sequential anchor-conditioned sampling.
#include <iostream>
#include <algorithm>
#include <map>

#include <spdlog/spdlog.h>

#include "cli/anchor_input.h"
#include "cli/command.h"
#include "voxscene/generate/generate_job.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/scene_splits.h"
#include "voxscene/io/upstream_anchors.h"
#include "voxscene/util/runtime.h"

namespace voxscene::cli {

namespace {

// What a run leaves and how to look at it (on stderr: stdout is the JSON result).
void printWhereToLook(const std::vector<AnchorScene>& scenes, const GenerateJobOptions& job, const std::string& program) {
  const std::vector<std::size_t> mine = shardScenes(scenes.size(), job.shard_index, job.shard_count);
  if (mine.empty()) return;
  const std::filesystem::path first = job.out / scenes[mine.front()].scene_id;
  const bool retrieved = retrieves(job);
  std::cerr << "\n" << mine.size() << " result folder" << (mine.size() == 1 ? "" : "s") << " in " << job.out.string()
            << ", e.g. " << first.string() << ":\n"
            << "  objects.json, layout.vdb, topdown.png"
            << (retrieved ? ", scene.glb (open it in any glTF viewer: Blender, https://gltf-viewer.donmccurdy.com)" : "")
            << (retrieved && job.views ? ", persp.png" : "") << "\n"
            << "A page of them all (metrics, renders, a 3D viewer): " << program << " report " << job.out.string()
            << " --out " << (job.out / "report").string() << "\n";
}

}  // namespace

Action setupGenerate(CLI::App& sub, const CommonOptions& common) {
  struct Opt {
    AnchorInputFlags input;
    std::string order = "largest", shard = "0/1";
    std::filesystem::path split_file;
    std::string split = "test";
    GenerateJobOptions job;
    bool no_retrieve = false;
    std::filesystem::path cad;
    PlacementFlags placement;
  };
  auto o = std::make_shared<Opt>();
  addAnchorInputFlags(sub, o->input);
  sub.add_option("--model", o->job.model,
                 "Run folder of `voxscene train-ldm` or a model package (default: the shipped model of each "
                 "scene's room type, data/models)");
  sub.add_option("--out", o->job.out, "Output folder: one result folder per scene")->required();
  sub.add_option("--vqvae", o->job.vqvae, "VQ-VAE run (default: the one the LDM was trained with)");
  sub.add_option("--order", o->order,
                 "Anchor order: largest (default: big objects first, small ones fill around them), given, random");
  sub.add_option("--attempts", o->job.generate.attempts, "Draws per object before it is marked empty/rejected")
      ->check(CLI::Range(1, 1000));
  sub.add_option("--min-inside", o->job.generate.min_inside,
                 "Share of an object's voxels that must lie in its anchor box grown by 2E")
      ->check(finiteIn(0, 1));
  addSamplerOption(sub, o->job.sampler, "ddim | ddpm (default: the run's ldm.sampler)");
  sub.add_option("--steps", o->job.steps, "DDIM steps (default: the run's ldm.sample_steps)")
      ->check(CLI::Range(1, 100000));
  sub.add_option("--shard", o->shard, "i/n: generate only every n-th scene starting at i (cluster array jobs)");
  CLI::Option* index = sub.add_option(
      "--retrieve", o->job.retrieve_index,
      "Asset index (`voxscene assets index`) to retrieve from (default: the default CAD database, see --cad)");
  CLI::Option* cad = sub.add_option(
      "--cad", o->cad,
      "CAD folder (3D-FUTURE layout) to retrieve from, indexed once into the cache (default: $VOXSCENE_CAD, else "
      "data/cad, imported from the installed Sweet Home 3D catalogs the first time)");
  sub.add_flag("--no-retrieve", o->no_retrieve, "Voxels only: no CAD models, no scene.glb, no persp.png")
      ->excludes(index)
      ->excludes(cad);
  sub.add_flag("--no-views", [o](std::int64_t) { o->job.views = false; },
               "No persp.png (shelves: front.png) of the retrieved scene (batch runs)");
  sub.add_option("--split-file", o->split_file, "splits.json of `voxscene synth`: generate only the scenes of --split");
  sub.add_option("--split", o->split, "Split of --split-file (train | val | test)");
  CLI::Option* jobs = sub.add_option("--jobs", o->job.jobs,
                 "Scenes generated at once, one model copy each (default: one a core; with --threads unset each "
                 "scene samples on one torch thread, which holds its speed beside other processes)")
      ->check(CLI::Range(1, 1024));
  sub.add_option("--batch-scenes", o->job.batch_scenes,
                 "Scenes each worker generates in lockstep, the k-th object of each sampled in one batch (the same "
                 "results; higher throughput, each scene waits for its group)")
      ->check(CLI::Range(1, 4096));
  sub.add_option_function<std::string>(
         "--generator", [o](const std::string& g) { o->job.learned = g == "ldm"; },
         "ldm (default: the model samples each object) | anchor-box (no model: each object takes its anchor's "
         "box, as the fallback places it, on the model's lattice; every later step unchanged)")
      ->check(CLI::IsMember({"ldm", "anchor-box"}));
  sub.add_flag("--no-anchor-fallback", [o](std::int64_t) { o->job.generate.anchor_fallback = false; },
               "Leave an object the model fails on empty/rejected instead of placing it in its anchor's box");
  sub.add_flag("--no-pull-inside", [o](std::int64_t) { o->job.generate.pull_inside = false; },
               "Generate at the anchors as given, even where they poke out of the floor (the paper)");
  addPlacementOptions(sub, o->job.retrieve, "With retrieval: ", o->placement);
  sub.add_flag("--overwrite", o->job.overwrite, "Redo scenes that already have a result folder");
  return [o, &common, jobs] {
    guardOutput(o->job.out, OutputKind::kResults,
                {o->input.anchors, o->input.floors, o->job.model, o->job.vqvae, o->job.retrieve_index, o->split_file,
                 o->cad});
    applyConfigPlacement(common, o->placement, o->job.retrieve);
    if (!o->no_retrieve && o->job.retrieve_index.empty()) {
      o->job.cad = CadDatabaseOptions{};
      o->job.cad->cad = o->cad;
      o->job.cad->threads = common.threads;
    }
    std::vector<AnchorScene> scenes = readAnchorInput(o->input);
    if (!o->split_file.empty()) {
      const std::map<std::string, std::string> split_of = readSceneSplits(o->split_file);
      if (std::none_of(split_of.begin(), split_of.end(), [&](const auto& e) { return e.second == o->split; }))
        throw FormatError(o->split_file.string() + ": no scene in split '" + o->split + "'");
      std::vector<AnchorScene> kept;
      for (auto& s : scenes)
        if (auto it = split_of.find(s.scene_id); it != split_of.end() && it->second == o->split)
          kept.push_back(std::move(s));
      spdlog::info("generate: {} of {} scenes are in split '{}' of {}", kept.size(), scenes.size(), o->split,
                   o->split_file.string());
      scenes = std::move(kept);
    }
    std::tie(o->job.shard_index, o->job.shard_count) = parseShard(o->shard, "--shard");
    o->job.generate.order = parseAnchorOrder(o->order, "--order");
    o->job.generate.seed = common.seed;
    o->job.device = common.device;
    const SamplingThreads st = samplingThreads(common.threads, jobs->count() ? o->job.jobs : 0);
    applyRuntimeSettings(st.torch_threads);
    o->job.jobs = st.jobs;
    spdlog::debug("generate: {} scenes at once, {} torch threads each", st.jobs, st.torch_threads);
    const GenerateJobResult r = runGenerateJob(scenes, o->job);
    Json j = toJson(r);
    j["out"] = o->job.out.string();
    std::cout << j.dump() << "\n";
    if (!common.quiet) printWhereToLook(scenes, o->job, common.command_line.substr(0, common.command_line.find(' ')));
  };
}

}  // namespace voxscene::cli
