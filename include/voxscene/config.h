// Configs are plain structs with in-class defaults. Each lists its fields once in
// `visit`, which drives reading (unknown keys are errors), writing the resolved config
// beside outputs, and printing. Precedence: defaults < config file < flags.
#pragma once

#include <filesystem>
#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace voxscene {

// The global grid G_o and the voxeliser (Appendix A.1).
struct VoxelConfig {
  float voxel_size = 0.075f;   // s_v, metres
  // Surface band b, voxel units: a voxel is surface when its centre lies within b of a
  // triangle. sqrt(3)/2 covers every voxel a triangle passes through, so thin parts
  // (legs, boards) never break apart; openings narrower than 2b get closed.
  float surface_band = 0.87f;
  bool parity = true;          // Embree ray parity rescues interiors of open shells
  bool hole_fill = true;       // cavities not reachable from outside become solid
  float default_room_height = 2.8f;  // metres, where the scene states none

  template <class V>
  void visit(V& v) {
    v("voxel_size", voxel_size);
    v("surface_band", surface_band);
    v("parity", parity);
    v("hole_fill", hole_fill);
    v("default_room_height", default_room_height);
  }
  void validate(const std::string& where) const;
};

// The local block G_l and the anchor shift (Method, Training Policy).
struct BlockConfig {
  int size = 32;                        // K: the block is K^3 voxels
  glm::ivec3 shift_extent{2, 0, 2};     // E, voxels per axis

  template <class V>
  void visit(V& v) {
    v("size", size);
    v("shift_extent", shift_extent);
  }
  void validate(const std::string& where) const;
};

struct ProjectConfig {
  std::string name = "room_cpu";
  VoxelConfig voxel;
  BlockConfig block;

  template <class V>
  void visit(V& v) {
    v("name", name);
    v.section("voxel", voxel);
    v.section("block", block);
  }
  void validate(const std::string& where) const;
};

// Reads a config file over the defaults. Throws ConfigError naming the file and key
// for unknown keys, wrong types and out-of-range values.
ProjectConfig loadConfig(const std::filesystem::path& path);
// Same, from JSON already parsed; `origin` names it in errors.
ProjectConfig configFromJson(const nlohmann::json& j, const std::string& origin);
// The resolved config as JSON (every field, defaults included).
nlohmann::json configToJson(const ProjectConfig& cfg);
// Writes the resolved config into `dir`/config.json atomically.
void saveResolvedConfig(const ProjectConfig& cfg, const std::filesystem::path& dir);

}  // namespace voxscene
