#include "voxscene/config.h"

#include <set>

#include <spdlog/fmt/fmt.h>

#include "voxscene/error.h"
#include "voxscene/io/json_io.h"

namespace voxscene {
namespace {

// Reads fields from a JSON object, remembering which keys were used so that the rest
// can be reported as unknown.
class Reader {
 public:
  Reader(const Json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (!j_.is_object()) throw ConfigError(where_ + ": expected a JSON object");
  }

  template <class T>
  void operator()(const char* key, T& value) {
    auto it = j_.find(key);
    if (it == j_.end()) return;
    used_.insert(key);
    read(*it, value, where_ + "." + key);
  }

  template <class S>
  void section(const char* key, S& sub) {
    auto it = j_.find(key);
    if (it == j_.end()) return;
    used_.insert(key);
    Reader r(*it, where_ + "." + key);
    sub.visit(r);
    r.finish();
  }

  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!used_.count(it.key()))
        throw ConfigError(where_ + ": unknown key '" + it.key() + "'");
  }

 private:
  static void read(const Json& v, float& out, const std::string& w) {
    if (!v.is_number()) throw ConfigError(w + ": expected a number, got " + v.dump());
    out = v.get<float>();
  }
  static void read(const Json& v, int& out, const std::string& w) {
    if (!v.is_number_integer()) throw ConfigError(w + ": expected an integer, got " + v.dump());
    out = v.get<int>();
  }
  static void read(const Json& v, bool& out, const std::string& w) {
    if (!v.is_boolean()) throw ConfigError(w + ": expected true or false, got " + v.dump());
    out = v.get<bool>();
  }
  static void read(const Json& v, std::string& out, const std::string& w) {
    if (!v.is_string()) throw ConfigError(w + ": expected a string, got " + v.dump());
    out = v.get<std::string>();
  }
  static void read(const Json& v, Sampler& out, const std::string& w) {
    if (!v.is_string()) throw ConfigError(w + ": expected a string, got " + v.dump());
    out = parseSampler(v.get<std::string>(), w);
  }
  static void read(const Json& v, glm::ivec3& out, const std::string& w) {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number_integer() || !v[1].is_number_integer() ||
        !v[2].is_number_integer())
      throw ConfigError(w + ": expected three integers [x, y, z], got " + v.dump());
    out = {v[0].get<int>(), v[1].get<int>(), v[2].get<int>()};
  }

  const Json& j_;
  std::string where_;
  std::set<std::string> used_;
};

class Writer {
 public:
  explicit Writer(Json& j) : j_(j) {}
  template <class T>
  void operator()(const char* key, const T& value) {
    j_[key] = value;
  }
  void operator()(const char* key, const glm::ivec3& v) { j_[key] = {v.x, v.y, v.z}; }
  void operator()(const char* key, const Sampler& v) { j_[key] = samplerName(v); }
  // Floats through their shortest decimal form, so 0.075 stays 0.075 in the JSON.
  void operator()(const char* key, const float& v) { j_[key] = std::stod(fmt::format("{}", v)); }
  template <class S>
  void section(const char* key, S& sub) {
    Json s = Json::object();
    Writer w(s);
    sub.visit(w);
    j_[key] = s;
  }

 private:
  Json& j_;
};

void require(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw ConfigError(where + ": " + what);
}

}  // namespace

Sampler parseSampler(const std::string& name, const std::string& where) {
  if (name == "ddim") return Sampler::kDdim;
  if (name == "ddpm") return Sampler::kDdpm;
  throw ConfigError(where + ": '" + name + "' is neither ddim nor ddpm");
}

const char* samplerName(Sampler sampler) { return sampler == Sampler::kDdpm ? "ddpm" : "ddim"; }

void VoxelConfig::validate(const std::string& w) const {
  require(voxel_size > 0.f && voxel_size < 10.f, w + ".voxel_size", "must be in (0, 10) metres");
  require(surface_band >= 0.f && surface_band <= 4.f, w + ".surface_band", "must be in [0, 4] voxels");
  require(default_room_height > 0.f, w + ".default_room_height", "must be positive");
}

void BlockConfig::validate(const std::string& w) const {
  require(size >= 8 && size % 4 == 0, w + ".size", "must be a multiple of 4, at least 8");
  for (int a = 0; a < 3; ++a)
    require(shift_extent[a] >= 0 && 2 * shift_extent[a] < size, w + ".shift_extent",
            "each component must be in [0, size/2)");
  // The block cache stores signed squared distances as int8: T^2 <= 127.
  require(sdf_truncation >= 1 && sdf_truncation <= 11, w + ".sdf_truncation", "must be in [1, 11] voxels");
}

void RetrieveConfig::validate(const std::string& w) const {
  // Squared grid distances are stored as uint16: 3 (K_A - 1)^2 must stay below 65536.
  require(asset_resolution >= 8 && asset_resolution <= 128, w + ".asset_resolution", "must be in [8, 128]");
  require(sigma > 0.f && sigma <= 16.f, w + ".sigma", "must be in (0, 16] voxels");
  require(anisotropy_threshold >= 1.f, w + ".anisotropy_threshold", "must be at least 1");
  require(style_iou >= 0.f && style_iou <= 1.f, w + ".style_iou", "must be in [0, 1]");
  require(style_size_ratio >= 1.f, w + ".style_size_ratio", "must be at least 1");
  require(top_k >= 1, w + ".top_k", "must be at least 1");
}

void VqvaeConfig::validate(const std::string& w) const {
  require(codebook_size >= 2 && codebook_size <= 65536, w + ".codebook_size", "must be in [2, 65536]");
  require(code_dim >= 1 && code_dim <= 1024, w + ".code_dim", "must be in [1, 1024]");
  require(base_channels >= 2 && base_channels <= 1024, w + ".base_channels", "must be in [2, 1024]");
  require(commitment >= 0.f, w + ".commitment", "must be non-negative");
  require(ema_decay > 0.f && ema_decay < 1.f, w + ".ema_decay", "must be in (0, 1)");
  require(dead_code_threshold >= 0.f, w + ".dead_code_threshold", "must be non-negative");
  require(sdf_weight >= 0.f, w + ".sdf_weight", "must be non-negative");
  require(learning_rate > 0.f && learning_rate < 1.f, w + ".learning_rate", "must be in (0, 1)");
  require(batch_size >= 1, w + ".batch_size", "must be at least 1");
  require(steps >= 0, w + ".steps", "must be non-negative");
  require(checkpoint_every >= 1, w + ".checkpoint_every", "must be at least 1");
  require(log_every >= 1, w + ".log_every", "must be at least 1");
}

void LdmConfig::validate(const std::string& w) const {
  require(base_channels >= 8 && base_channels <= 1024 && base_channels % 8 == 0, w + ".base_channels",
          "must be a multiple of 8 in [8, 1024]");
  require(levels >= 1 && levels <= 4, w + ".levels", "must be in [1, 4]");
  require(res_blocks >= 1 && res_blocks <= 8, w + ".res_blocks", "must be in [1, 8]");
  require(cond_channels >= 1 && cond_channels <= 1024, w + ".cond_channels", "must be in [1, 1024]");
  require(timesteps >= 2 && timesteps <= 10000, w + ".timesteps", "must be in [2, 10000]");
  require(schedule == "cosine" || schedule == "linear", w + ".schedule", "must be cosine or linear");
  require(learning_rate > 0.f && learning_rate < 1.f, w + ".learning_rate", "must be in (0, 1)");
  require(weight_decay >= 0.f, w + ".weight_decay", "must be non-negative");
  require(ema_decay >= 0.f && ema_decay < 1.f, w + ".ema_decay", "must be in [0, 1)");
  require(mask_prob >= 0.f && mask_prob <= 1.f, w + ".mask_prob", "must be in [0, 1]");
  require(sample_steps >= 1 && sample_steps <= timesteps, w + ".sample_steps", "must be in [1, timesteps]");
  require(batch_size >= 1, w + ".batch_size", "must be at least 1");
  require(steps >= 0, w + ".steps", "must be non-negative");
  require(checkpoint_every >= 1, w + ".checkpoint_every", "must be at least 1");
  require(log_every >= 1, w + ".log_every", "must be at least 1");
}

void ProjectConfig::validate(const std::string& w) const {
  voxel.validate(w + ".voxel");
  block.validate(w + ".block");
  retrieve.validate(w + ".retrieve");
  vqvae.validate(w + ".vqvae");
  ldm.validate(w + ".ldm");
}

ProjectConfig configFromJson(const Json& j, const std::string& origin) {
  ProjectConfig cfg;
  if (j.is_object() && j.contains(kPlacementSection)) {  // not the model's: read by retrieve and generate
    Json rest = j;
    rest.erase(kPlacementSection);
    return configFromJson(rest, origin);
  }
  Reader r(j, origin);
  cfg.visit(r);
  r.finish();
  cfg.validate(origin);
  return cfg;
}

ProjectConfig loadConfig(const std::filesystem::path& path) {
  Json j;
  try {
    j = readJsonFile(path);
  } catch (const IoError& e) {
    throw ConfigError(std::string("config: ") + e.what());
  }
  return configFromJson(j, path.string());
}

Json placementSection(const std::filesystem::path& path) {
  if (path.empty()) return Json::object();
  Json j;
  try {
    j = readJsonFile(path);
  } catch (const IoError& e) {
    throw ConfigError(std::string("config: ") + e.what());
  }
  if (!j.is_object() || !j.contains(kPlacementSection)) return Json::object();
  if (!j[kPlacementSection].is_object())
    throw ConfigError(path.string() + "." + kPlacementSection + ": expected an object of placement options");
  return j[kPlacementSection];
}

Json configToJson(const ProjectConfig& cfg) {
  Json j = Json::object();
  Writer w(j);
  const_cast<ProjectConfig&>(cfg).visit(w);
  return j;
}

void saveResolvedConfig(const ProjectConfig& cfg, const std::filesystem::path& dir) {
  writeJsonFileAtomic(dir / "config.json", configToJson(cfg));
}

}  // namespace voxscene
