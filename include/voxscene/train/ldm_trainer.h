// Training (`train-ldm`) and evaluation (`eval-ldm`) of the LDM over a block cache and
// a trained VQ-VAE (no torch here: the models' interfaces only).
//
// A training sample (Training Policy) from a cached canonical block of object i:
//  1. δ_l, δ uniform in [-E, E] ∩ Z^3 (E = block.shift_extent; both 0 with
//     ldm.anchor_shift off). The block content moves by δ_l (the cache has no margin,
//     so the uncovered layers repeat the edge voxels: E voxels of K);
//  2. every other object of the room is independently pending with p = ldm.mask_prob,
//     else generated: generated objects enter c_gen through their voxels in the block,
//     pending ones enter c_p through their ground-truth box (ldm.pending off: they are
//     left out of the conditions altogether);
//  3. the target anchor is the object's box moved by δ (its own axes); c_t its box
//     grown by 2E and the kernel at its centre;
//  4. z_0 = the VQ-VAE's quantised latent of the shifted block.
//
// Run folder: checkpoint.pt (LdmModel::save, atomic), config.json, log.jsonl (step,
// loss, val_loss at checkpoints, samples_per_s, elapsed_s). The sample stream is fixed
// by (seed, step), so a resumed run continues it.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voxscene/config.h"
#include "voxscene/io/json_io.h"
#include "voxscene/model/data_parallel.h"
#include "voxscene/util/device.h"

namespace voxscene {

struct LdmTrainOptions {
  ProjectConfig config;                 // resolved; config.ldm drives model and policy
  std::filesystem::path data;           // block folder
  std::filesystem::path vqvae;          // VQ-VAE run folder (checkpoint.pt)
  std::filesystem::path out;            // run folder
  std::int64_t steps = -1;              // -1: config.ldm.steps
  int batch = -1;                       // -1: config.ldm.batch_size
  bool resume = false;
  std::string command_line;  // recorded in RUN/commands.txt once the run has started
  Device device = Device::kCpu;
  std::uint64_t seed = 0;
  const std::atomic<bool>* stop = nullptr;
  DataParallelOptions parallel;  // as VqvaeTrainOptions::parallel; rank 0 also validates
};

struct LdmTrainResult {
  std::int64_t first_step = 0, last_step = 0;
  std::size_t train_blocks = 0;
  std::int64_t parameters = 0;
  double seconds = 0, steps_per_s = 0, samples_per_s = 0;
  double loss = 0;       // mean training loss of the last log interval
  double val_loss = -1;  // at the end (-1: no val blocks)
  float latent_scale = 0;
  bool interrupted = false;
};

LdmTrainResult trainLdm(const LdmTrainOptions& opt);
// The result as train-ldm prints it (one key a field).
Json toJson(const LdmTrainResult& r);

struct LdmEvalOptions {
  std::filesystem::path run;            // LDM run folder
  std::filesystem::path data;           // block folder (records, classes, rooms path)
  std::filesystem::path rooms;          // room folders (default: the cache's "rooms")
  std::filesystem::path vqvae;          // default: the run's VQ-VAE
  std::string profile = "jitter";       // exact | a name in noise_profiles
  std::filesystem::path noise_profiles = "configs/noise_profiles.json";
  std::string split = "val";
  std::size_t max_blocks = 0;           // 0: all
  std::optional<Sampler> sampler;       // none: the run's config
  int steps = 0;                        // 0: the run's config
  int batch = 8;
  Device device = Device::kCpu;
  std::uint64_t seed = 0;
};

struct LdmEvalResult {
  std::size_t objects = 0;
  double gt_iou = 0;           // mean over objects of IoU(generated τ = 2, true object voxels)
  double gt_iou_pooled = 0;    // pooled over all objects
  double empty_rate = 0;       // share of objects with no generated target voxel
  double context_overlap = 0;  // share of generated target voxels on c_gen voxels (pooled)
  double seconds = 0, seconds_per_object = 0;
  std::string profile;
  Sampler sampler = Sampler::kDdim;
  int steps = 0;
};

// Each object of the split at its noisy anchor (the profile applied to its room's
// boxes, seeded per room): the block re-extracted from the room's G_o in the anchor
// frame, a seeded context mask, one sample, decoded, compared with the object's own
// voxels in that block.
LdmEvalResult evalLdm(const LdmEvalOptions& opt);
// The result as eval-ldm prints it (one key a field; the sampler by name).
Json toJson(const LdmEvalResult& r);

}  // namespace voxscene
