#include "voxscene/demo/demo.h"

#include <algorithm>
#include <chrono>

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "voxscene/assets/sh3d_import.h"
#include "voxscene/config.h"
#include "voxscene/error.h"
#include "voxscene/generate/generate_job.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/future_db.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/model/model_package.h"
#include "voxscene/render/image.h"
#include "voxscene/render/render_input.h"
#include "voxscene/render/renderer.h"
#include "voxscene/retrieve/asset_index.h"
#include "voxscene/util/data_dir.h"

namespace voxscene {

namespace fs = std::filesystem;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The CAD folder: the given one, else data/cad, imported from the installed Sweet Home
// 3D catalogs the first time (about 6 s).
fs::path ensureCad(const DemoOptions& opt) {
  fs::path cad = opt.cad;
  if (cad.empty()) {
    const fs::path shipped = dataDir() / "data" / "cad", cached = cacheDir() / "cad";
    if (fs::is_regular_file(shipped / "model_info.json")) return shipped;
    if (fs::is_regular_file(cached / "model_info.json")) return cached;
    // An installed, read-only share/voxscene: the import goes to the user's cache.
    cad = access((dataDir() / "data").c_str(), W_OK) == 0 ? shipped : cached;
  }
  if (fs::is_regular_file(cad / "model_info.json")) return cad;
  const auto catalogs = defaultSh3dCatalogs();
  if (catalogs.empty())
    throw ConfigError("demo: no CAD folder at " + cad.string() +
                      " and no Sweet Home 3D catalogs in /usr/share/sweethome3d/furniture to import "
                      "(install sweethome3d-furniture, or give a CAD folder)");
  spdlog::info("demo: importing {} Sweet Home 3D catalogs into {}", catalogs.size(), cad.string());
  Sh3dImportOptions io;
  io.out_dir = cad;
  io.classes = readSh3dClassTable(defaultSh3dClassTablePath());
  importSh3dCatalogs(catalogs, io);
  return cad;
}

// The retrieval index of the CAD folder, built beside the outputs when missing or stale.
fs::path ensureIndex(const fs::path& cad, const fs::path& file, int threads) {
  const ProjectConfig cfg = loadConfig(configsDir() / "room_cpu.json");
  if (fs::exists(file)) {
    try {
      AssetIndex::load(file, cfg);
      return file;
    } catch (const ConfigError& e) {
      spdlog::info("demo: rebuilding the asset index ({})", e.what());
    }
  }
  spdlog::info("demo: indexing the CAD folder {} -> {}", cad.string(), file.string());
  AssetIndex::build(FutureDatabase::open(cad), cfg, threads).save(file);
  return file;
}

void renderView(const fs::path& folder, RenderView view, int size, int threads, std::vector<fs::path>& pngs) {
  RenderOptions ro = defaultRenderOptions();
  ro.width = ro.height = size;
  ro.threads = threads;
  RenderInputOptions in;
  const std::vector<RenderScene> scenes = loadRenderScenes(folder, in);
  if (scenes.empty()) return;
  const fs::path png = folder / (std::string(toString(view)) + ".png");
  writePng(png, render(scenes.front(), view, ro));
  pngs.push_back(png);
}

}  // namespace

std::vector<fs::path> nativeExampleFiles(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) throw IoError(dir.string() + ": no examples folder");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    const Json j = readJsonFile(e.path());
    if (j.is_object() && j.value("format", "") == "voxscene-anchors") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw IoError(dir.string() + ": no native anchors file (format voxscene-anchors)");
  return out;
}

DemoResult runDemo(const DemoOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  DemoResult res;
  const fs::path examples = opt.examples.empty() ? dataDir() / "data" / "examples" : opt.examples;
  std::vector<fs::path> files = nativeExampleFiles(examples);
  if (!opt.only.empty()) {
    std::vector<fs::path> kept;
    for (const auto& f : files)
      if (std::find(opt.only.begin(), opt.only.end(), f.stem().string()) != opt.only.end()) kept.push_back(f);
    if (kept.empty()) throw ConfigError("demo: only matches none of the examples in " + examples.string());
    files = kept;
  }
  // Fail before any work when a room type has no model.
  std::vector<std::vector<AnchorScene>> scenes;
  for (const auto& f : files) {
    scenes.push_back(readAnchors(f));
    for (const auto& s : scenes.back()) defaultModelFor(s.room_type, opt.models);
  }
  fs::create_directories(opt.out);
  const fs::path cad = ensureCad(opt);
  const fs::path index = ensureIndex(cad, opt.out / "cad.vsidx", opt.threads);
  res.setup_seconds = secondsSince(t0);

  for (std::size_t k = 0; k < files.size(); ++k) {
    const auto t1 = std::chrono::steady_clock::now();
    const std::string example = files[k].stem().string();
    // One folder an example file; the shipped model of each scene's room type.
    GenerateJobOptions job;
    job.out = opt.out / example;
    job.models_dir = opt.models;
    job.retrieve_index = index;
    job.overwrite = true;
    job.device = opt.device;
    job.generate.seed = opt.seed;
    runGenerateJob(scenes[k], job);
    for (const auto& s : scenes[k]) {
      DemoScene d;
      d.example = example;
      d.scene_id = s.scene_id;
      d.room_type = s.room_type;
      d.folder = job.out / s.scene_id;
      d.glb = d.folder / "scene.glb";
      d.pngs.push_back(d.folder / "topdown.png");
      renderView(d.folder, RenderView::kPersp, 512, opt.threads, d.pngs);
      if (s.room_type == "shelf") renderView(d.folder, RenderView::kFront, 512, opt.threads, d.pngs);
      for (const auto& o : readResultObjects(d.folder / "objects.json").objects) {
        ++d.objects;
        d.placed += o.status == ResultStatus::kPlaced;
      }
      d.seconds = secondsSince(t1);
      res.scenes.push_back(d);
    }
  }
  res.seconds = secondsSince(t0);
  return res;
}

}  // namespace voxscene
