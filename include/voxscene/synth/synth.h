// `voxscene synth`: a synthetic scene world furnished with the real models of a CAD
// folder. Rooms (bedroom, livingroom, diningroom) are arranged by designer
// rules, tight as people furnish them (floors drawn for their main group, furniture
// flush with walls and each other, chairs pushed under tables; meshes checked not to
// interpenetrate), M3D-Shelf-style shelves checked collision-free at voxel
// level, and everything written in the formats every later stage reads (docs/formats.md §2–4):
//
//   <out>/houses/<house uid>.json   one 3D-FRONT house a scene, one room in it; the
//                                   reader's scene id is "<house uid>_<room instanceid>"
//   <out>/future/                   a self-contained 3D-FUTURE folder: model_info.json
//                                   with the input entries (verbatim) of every model used,
//                                   the model folders hard-linked from --future (copied
//                                   where a link is impossible), plus the generated
//                                   parametric shelves (<house uid>-body)
//   <out>/anchors/gt.json           ground-truth anchors (the boxes the reader computes)
//   <out>/anchors/<profile>.json    noisy anchors, one file a profile of
//                                   configs/noise_profiles.json (exact, jitter, heavy, crowd)
//   <out>/splits.json               train/val/test scene ids (deterministic in the seed)
//   <out>/holdout.json              models held out of train/val, by class
//   <out>/synth.json                the options, counts and statistics of the run
//
// Anchors are in the room frame the reader produces (house frame minus the floor's
// bounding-box centre). Same options and seed ⇒ byte-identical files, whatever the
// thread count (one std::mt19937_64 a scene, seeded from the seed and the scene index).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "voxscene/voxel/voxelizer.h"

namespace voxscene {

struct SynthOptions {
  std::string room_type;          // bedroom | livingroom | diningroom | shelf
  int count = 10;                 // scenes
  std::uint64_t seed = 0;
  std::filesystem::path future;   // input CAD folder (3D-FUTURE format)
  std::filesystem::path out;
  // Voxel size, metres, of the shelves' collision check and of the rooms' height (n + 1/2
  // voxels); <= 0: configs/room_cpu.json for rooms, configs/shelf_cpu.json for shelves
  // (the sizes the scenes are later voxelised at). Room furniture is checked finer.
  float voxel_size = 0.f;
  VoxelizeOptions voxelize;
  std::filesystem::path noise_profiles;  // empty: configsDir()/noise_profiles.json
  float holdout_share = 0.2f;     // of each class's models, seen only in test scenes
  float val_share = 0.1f, test_share = 0.1f;
  int threads = 0;                // <= 0: all hardware threads
  int ascii_views = 0;            // ASCII top views of the first N scenes in the result
};

struct SynthSceneInfo {
  std::string scene_id;    // as the 3D-FRONT reader names it
  std::string house_file;  // relative to `out`
  std::string split;       // train | val | test
  int objects = 0;         // generation targets (structure not counted)
  int attempts = 0;        // layouts tried until one met the rules
};

struct SynthResult {
  std::vector<SynthSceneInfo> scenes;  // in index order
  int models_used = 0;
  long long candidates = 0, rejected = 0;  // placements tried / refused (box test, then voxels)
  int voxelizations = 0;                   // distinct (model, rotation, height residue, pitch)
  double seconds = 0;
  // Layout statistics by name (objects_per_scene_mean, beds_against_wall_share, ...),
  // also written to synth.json.
  std::map<std::string, double> stats;
  std::string ascii;  // the ASCII top views asked for (SynthOptions::ascii_views)
};

// Shelf scenes: half of them use an open catalog shelf of class largeshelf (its
// compartments found in its voxels), the others a parametric board shelf; the shelf is
// structure (the reader puts it in RoomScene::structure), the items are the objects.
//
// Generates and writes everything above. Throws ConfigError for a bad room type, count
// or share, or a CAD folder without the classes a room type needs (naming them);
// IoError / FormatError from reading the CAD folder and writing `out`. Files are
// written atomically; the anchors and splits are written last.
SynthResult runSynth(const SynthOptions& opt);

}  // namespace voxscene
