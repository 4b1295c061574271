// Sampling objects with a trained LDM run: the piece `eval-ldm` and `generate` share.
// A request is one object's conditions (from a block of the current G_o, the target
// anchor and the pending anchors) and a seed; the answer is the decoded K^3 state
// block in the anchor's frame, whose τ = 2 voxels are the generated object.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "voxscene/blocks/block_shard.h"
#include "voxscene/blocks/local_block.h"
#include "voxscene/config.h"
#include "voxscene/model/ldm.h"
#include "voxscene/model/ldm_conditions.h"
#include "voxscene/model/vqvae.h"

namespace voxscene {

// N_c of a vocabulary: its names without a trailing "structure".
int objectClassCount(const std::vector<std::string>& names);

// The class vocabulary of a block cache: object classes first, "structure" last.
struct LdmClasses {
  std::vector<std::string> names;  // as in the rooms' class_names
  int objectClasses() const;       // N_c: names without "structure"
  int classOf(const std::string& category) const;  // -1 when not an object class
  // From the cache's index (or, for older caches, the first room's objects.json).
  // Throws FormatError when "structure" is not last or there are more than 64 classes.
  static LdmClasses of(const BlockDataset& data, const std::filesystem::path& where);
};

// Loads a VQ-VAE (a run folder, a package or a checkpoint file: vqvaeCheckpoint) and
// checks it was trained on blocks like `bc`.
VqvaeModel loadVqvaeRun(const std::filesystem::path& run, const BlockSetConfig& bc, Device device);

struct ObjectRequest {
  BlockConditions cond;
  std::uint64_t seed = 0;
};

struct ObjectSample {
  std::vector<std::uint8_t> state;  // K^3 decoded states
  std::size_t target_voxels = 0;    // τ = 2 count
};

// A trained LDM with its VQ-VAE and resolved config. Thread-safety: one thread at a
// time per instance (it owns an LdmModel and a VqvaeModel); load one per worker.
class LdmRun {
 public:
  // `model`: a train-ldm run, a model package or a checkpoint (resolveModelFiles);
  // `vqvae` empty: the package's VQ-VAE, else the run recorded in the checkpoint.
  static LdmRun load(const std::filesystem::path& model, const std::filesystem::path& vqvae = {},
                     Device device = Device::kCpu);

  // Throws ConfigError when the blocks' K, voxel size or classes differ from training.
  void checkCompatible(const BlockSetConfig& bc, const LdmClasses& classes, const std::string& where) const;

  // The conditions of one object: `block` is the G_o block in the target anchor's frame
  // (extractLocalBlock at the anchor, shift 0); `generated(instance)` says which of its
  // instances are already generated (structure always counts).
  ObjectRequest request(const LocalBlock& block, const ClassBox& target, const std::vector<ClassBox>& pending,
                        std::function<bool(std::int32_t)> generated, std::uint64_t seed) const;

  // Samples and decodes the requests (batched); sampler/steps as in LdmModel::sample.
  std::vector<ObjectSample> sampleObjects(const std::vector<ObjectRequest>& requests, Sampler sampler,
                                          int steps) const;

  ProjectConfig config;
  std::vector<std::string> class_names;
  float voxel_size = 0;
  int block_size = 0;

 private:
  std::shared_ptr<LdmModel> ldm_;
  std::shared_ptr<VqvaeModel> vqvae_;
};

}  // namespace voxscene
