#include "voxscene/model/ldm_sampling.h"

#include <algorithm>

#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/model/model_package.h"
#include "voxscene/voxel/room_voxelizer.h"

namespace voxscene {

namespace fs = std::filesystem;

int objectClassCount(const std::vector<std::string>& names) {
  const bool has_structure = !names.empty() && names.back() == kStructureClass;
  return static_cast<int>(names.size()) - (has_structure ? 1 : 0);
}

int LdmClasses::objectClasses() const { return objectClassCount(names); }

int LdmClasses::classOf(const std::string& category) const {
  const int n = objectClasses();
  for (int i = 0; i < n; ++i)
    if (names[static_cast<std::size_t>(i)] == category) return i;
  return -1;
}

LdmClasses LdmClasses::of(const BlockDataset& data, const fs::path& where) {
  LdmClasses c;
  c.names = data.classNames();
  std::string from = (where / "index.json").string() + ".class_names";
  if (c.names.empty()) {
    // Caches written before index.json recorded the vocabulary: ask a room.
    const fs::path rooms = data.roomsDir();
    if (!data.records().empty() && !rooms.empty()) {
      const fs::path sidecar = rooms / data.records().front().scene_id / "objects.json";
      if (fs::exists(sidecar)) {
        const Json j = readJsonFile(sidecar);
        from = sidecar.string() + ".class_names";
        for (const auto& n : requireKey(j, "class_names", sidecar.string())) c.names.push_back(n.get<std::string>());
      }
    }
  }
  if (c.names.empty()) throw FormatError(from + ": no class vocabulary (re-run `voxscene blocks`)");
  for (std::size_t i = 0; i + 1 < c.names.size(); ++i)
    if (c.names[i] == kStructureClass) throw FormatError(from + ": \"structure\" must be the last class");
  if (c.objectClasses() < 1 || c.objectClasses() > 64)
    throw FormatError(from + ": " + std::to_string(c.objectClasses()) + " object classes (supported: 1 to 64)");
  return c;
}

VqvaeModel loadVqvaeRun(const fs::path& run, const BlockSetConfig& bc, Device device) {
  const fs::path ckpt = vqvaeCheckpoint(run);
  const Json extra = parseJson(VqvaeModel::readCheckpointExtra(ckpt), ckpt.string());
  const ProjectConfig cfg = configFromJson(extra.at("config"), ckpt.string() + ": config");
  const Json& mk = extra.at("model");
  if (mk.at("block_size").get<int>() != bc.size || mk.at("sdf_truncation").get<int>() != bc.sdf_truncation)
    throw ConfigError(ckpt.string() + ": a VQ-VAE of " + mk.dump() + ", the blocks are K = " + std::to_string(bc.size) +
                      ", T = " + std::to_string(bc.sdf_truncation));
  VqvaeModel m(cfg.vqvae, bc.size, bc.sdf_truncation, device, 0);
  m.load(ckpt);
  return m;
}

LdmRun LdmRun::load(const fs::path& model, const fs::path& vqvae, Device device) {
  const ModelFiles files = resolveModelFiles(model, vqvae);
  const fs::path& ckpt = files.ldm;
  const Json extra = parseJson(LdmModel::readCheckpointExtra(ckpt), ckpt.string());
  LdmRun r;
  r.config = configFromJson(extra.at("config"), ckpt.string() + ": config");
  const Json& mk = extra.at("model");
  for (const auto& n : mk.at("class_names")) r.class_names.push_back(n.get<std::string>());
  r.voxel_size = mk.at("voxel_size").get<float>();
  r.block_size = mk.at("block_size").get<int>();
  BlockSetConfig bc;
  bc.size = r.block_size;
  bc.voxel_size = r.voxel_size;
  bc.sdf_truncation = r.config.block.sdf_truncation;
  fs::path vq_run = files.vqvae;
  if (vq_run.empty()) {
    // The VQ-VAE the LDM was trained on (a relative path is beside the checkpoint).
    vq_run = fs::path(requireKey(extra, "vqvae", ckpt.string() + ": extra").get<std::string>());
    if (vq_run.is_relative()) vq_run = ckpt.parent_path() / vq_run;
  }
  r.vqvae_ = std::make_shared<VqvaeModel>(loadVqvaeRun(vq_run, bc, device));
  if (r.vqvae_->config().code_dim != mk.at("latent_channels").get<int>())
    throw ConfigError(vq_run.string() + ": VQ-VAE latents of " + std::to_string(r.vqvae_->config().code_dim) +
                      " channels, the LDM was trained on " + mk.at("latent_channels").dump());
  const LdmShape shape{r.block_size, r.vqvae_->config().code_dim, objectClassCount(r.class_names)};
  r.ldm_ = std::make_shared<LdmModel>(r.config.ldm, shape, device, 0);
  r.ldm_->load(ckpt);
  return r;
}

void LdmRun::checkCompatible(const BlockSetConfig& bc, const LdmClasses& classes, const std::string& where) const {
  if (bc.size != block_size || std::abs(bc.voxel_size - voxel_size) > 1e-6f * voxel_size)
    throw ConfigError(where + ": blocks of K = " + std::to_string(bc.size) + ", voxel size " +
                      std::to_string(bc.voxel_size) + "; the LDM was trained on K = " + std::to_string(block_size) +
                      ", voxel size " + std::to_string(voxel_size));
  if (classes.names != class_names)
    throw ConfigError(where + ": another class vocabulary than the LDM's (" + std::to_string(classes.names.size()) +
                      " vs " + std::to_string(class_names.size()) + " names; another room type?)");
}

ObjectRequest LdmRun::request(const LocalBlock& block, const ClassBox& target, const std::vector<ClassBox>& pending,
                              std::function<bool(std::int32_t)> generated, std::uint64_t seed) const {
  ConditionInputs in;
  in.lattice.frame = target.box;
  in.lattice.size = block.size;
  in.lattice.voxel_size = voxel_size;
  in.num_classes = objectClassCount(class_names);
  in.expand = config.block.shift_extent;
  in.cls = &block.cls;
  in.instance = &block.instance;
  in.generated = std::move(generated);
  if (config.ldm.pending) in.pending = pending;
  in.target = target;
  ObjectRequest r;
  r.cond = rasteriseConditions(in);
  r.seed = seed;
  return r;
}

std::vector<ObjectSample> LdmRun::sampleObjects(const std::vector<ObjectRequest>& requests, Sampler sampler,
                                                int steps) const {
  std::vector<ObjectSample> out;
  if (requests.empty()) return out;
  std::vector<BlockConditions> conds;
  std::vector<std::uint64_t> seeds;
  for (const auto& r : requests) {
    conds.push_back(r.cond);
    seeds.push_back(r.seed);
  }
  const std::vector<float> z = ldm_->sample(conds, seeds, sampler, steps);
  const VqvaeReconstruction rec = vqvae_->decodeLatents(z, static_cast<int>(requests.size()));
  const std::size_t n = static_cast<std::size_t>(block_size) * block_size * block_size;
  for (std::size_t b = 0; b < requests.size(); ++b) {
    ObjectSample s;
    s.state.assign(rec.state.begin() + static_cast<std::ptrdiff_t>(b * n),
                   rec.state.begin() + static_cast<std::ptrdiff_t>((b + 1) * n));
    s.target_voxels = static_cast<std::size_t>(std::count(s.state.begin(), s.state.end(), kBlockTarget));
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace voxscene
