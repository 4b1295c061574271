#include "voxscene/demo/demo.h"

#include <algorithm>
#include <chrono>

#include <spdlog/spdlog.h>

#include "voxscene/retrieve/cad_database.h"
#include "voxscene/config.h"
#include "voxscene/error.h"
#include "voxscene/generate/generate_job.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/model/model_package.h"
#include "voxscene/util/data_dir.h"

namespace voxscene {

namespace fs = std::filesystem;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  // The default CAD database, as `generate` uses it (retrieve/cad_database.h).
  CadDatabaseOptions cad;
  cad.cad = opt.cad;
  cad.threads = opt.threads;
  fs::path index;  // made (or checked) once here: the set-up time; each model's job loads it
  (void)loadCadIndex(ensureCadFolder(cad), loadConfig(configsDir() / "room_cpu.json"), cad, &index);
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
      for (const char* png : {"topdown.png", "persp.png", "front.png"})
        if (fs::exists(d.folder / png)) d.pngs.push_back(d.folder / png);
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
