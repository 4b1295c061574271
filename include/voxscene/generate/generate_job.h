// `voxscene generate` over an anchors file: many scenes, resume, shards, one result
// folder per scene (docs/formats.md §5), optionally retrieval in the same run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voxscene/retrieve/cad_database.h"
#include "voxscene/generate/generator.h"
#include "voxscene/retrieve/retriever.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/json_fwd.h"
#include "voxscene/util/device.h"

namespace voxscene {

// Writes objects.json, layout.vdb and topdown.png into `dir` (docs/formats.md §5), through a
// temporary sibling folder renamed into place: a reader never sees half a result, and
// an existing `dir` is replaced only once the new one is complete.
void writeGeneratedScene(const GeneratedScene& g, const std::filesystem::path& dir);

// Scene positions [0, n) of shard `index` of `count`: every count-th scene starting at
// index, so the shards of one file partition it and each gets a mix of the file.
std::vector<std::size_t> shardScenes(std::size_t n, int index, int count);
// "i/n" with 0 <= i < n; ConfigError naming --shard otherwise.
std::pair<int, int> parseShard(const std::string& s, const std::string& where = "shard");

struct GenerateJobOptions {
  std::filesystem::path out;        // one folder per scene_id
  std::filesystem::path model;      // LDM run or package; empty: each room type's shipped package
  std::filesystem::path models_dir; // where those packages are; empty: modelsDir() (data/models)
  std::filesystem::path vqvae;      // default: the run's
  std::filesystem::path retrieve_index;  // non-empty: retrieve after generating
  // With no retrieve_index: retrieve from this CAD database (retrieve/cad_database.h: the
  // default one, imported and indexed once) instead; none: voxels only.
  std::optional<CadDatabaseOptions> cad;
  RetrieveOptions retrieve;         // how (fit to the voxels and settle: on)
  bool views = true;                // after retrieval: persp.png (shelves: front.png too)
  GenerateOptions generate;
  // false: no model draws anything, each object takes its anchor's box (AnchorBoxGenerator,
  // `--generator anchor-box`) on the model's lattice; every later step unchanged.
  bool learned = true;
  std::optional<Sampler> sampler;   // none: the run's ldm.sampler
  int steps = 0;                    // 0: the run's ldm.sample_steps
  int shard_index = 0, shard_count = 1;
  bool overwrite = false;           // else scenes with a finished folder are skipped
  int jobs = 1;                     // scenes generated concurrently (one model copy each)
  // Scenes each worker generates in lockstep, their k-th objects sampled as one batch
  // (generateScenes): the same results as one by one, more objects a second on a CPU.
  int batch_scenes = 1;
  Device device = Device::kCpu;
};

struct GenerateJobResult {
  std::size_t scenes = 0, generated = 0, skipped = 0;
  std::filesystem::path index;  // the asset index retrieved from (empty: none)
  std::size_t objects = 0, placed = 0, empty = 0, rejected = 0, resampled = 0;
  std::size_t from_anchor = 0;  // placed in their anchor's box after the model failed
  std::size_t dropped = 0;      // the planner's objects of no class, rejected unread (in `rejected` too)
  double seconds = 0;                     // wall clock of the run
  double seconds_per_object = 0, seconds_per_scene = 0;  // generation time (latency), per worker
  double wall_seconds_per_object = 0;     // throughput: wall clock / objects
};

// Where a retrieving run gets its CAD folder (opt.cad) is settled before any scene is
// generated, so a missing catalog fails at once.
GenerateJobResult runGenerateJob(const std::vector<AnchorScene>& scenes, const GenerateJobOptions& opt);

// Whether the job retrieves (an index or a CAD database is given).
bool retrieves(const GenerateJobOptions& opt);

Json toJson(const GenerateJobResult& r);

}  // namespace voxscene
