// `voxscene demo`: the main job on the shipped defaults. The example anchors of
// data/examples (one native file a room type) go through generate (the shipped model
// of each room type, data/models) with its retrieval from the default CAD database (the
// installed Sweet Home 3D catalogs) and its views; the result is one folder a scene with
// objects.json, layout.vdb, scene.glb, topdown.png and persp.png (shelves: front.png).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "voxscene/util/device.h"

namespace voxscene {

struct DemoOptions {
  std::filesystem::path out;
  std::filesystem::path examples;  // empty: dataDir()/data/examples (util/data_dir.h)
  std::filesystem::path models;    // empty: modelsDir()
  // Empty: the default CAD database (retrieve/cad_database.h), imported and indexed once.
  std::filesystem::path cad;
  std::vector<std::string> only;   // example stems to run (empty: all native examples)
  std::uint64_t seed = 0;
  int threads = 0;
  Device device = Device::kCpu;
};

struct DemoScene {
  std::string example, scene_id, room_type;
  std::filesystem::path folder, glb;
  std::vector<std::filesystem::path> pngs;
  std::size_t objects = 0, placed = 0;
  double seconds = 0;  // from the start of its example file: generate + retrieve + render
};

struct DemoResult {
  std::vector<DemoScene> scenes;
  double seconds = 0, setup_seconds = 0;  // setup: CAD import and the asset index
};

// The native examples: every *.json of `dir` whose "format" is voxscene-anchors.
std::vector<std::filesystem::path> nativeExampleFiles(const std::filesystem::path& dir);

// Throws IoError / ConfigError naming what is missing (no examples, no model for a
// room type, no catalogs to import).
DemoResult runDemo(const DemoOptions& opt);

}  // namespace voxscene
