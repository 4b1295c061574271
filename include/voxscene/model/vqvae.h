// The VQ-VAE of the local blocks (Method, "Latent Space Compression", equation (1)).
//
// Input x of a K^3 block: 4 channels, one-hot state τ (free, context, target) and the
// target SDF scaled by 1/T (so in [-1, 1]). A 3D fully convolutional encoder E maps
// it to z_e of D channels at (K/4)^3; each latent cell is replaced by its nearest code
// of an M-entry codebook (z_q; straight-through gradient). One shared decoder D with a
// state head (3 logits per voxel, cross-entropy) and an SDF head (scaled SDF, L1):
//     L = CE(τ, H_state(D(z_q))) + β ||z_e - sg(z_q)||² + w_sdf |x_sdf/T - H_sdf(D(z_q))|
// The codebook itself is learned by EMA (no codebook loss term), and a code whose EMA
// assignment count drops below `dead_code_threshold` is restarted at a random encoder
// output. Adam at `learning_rate`. float32, on the CPU or a CUDA device.
//
// torch stays behind this interface (one translation unit: src/model/vqvae.cpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "voxscene/blocks/local_block.h"
#include "voxscene/config.h"
#include "voxscene/model/data_parallel.h"
#include "voxscene/util/device.h"

namespace voxscene {

// B blocks of K^3 voxels, block-major, x fastest within a block (LocalBlock layout).
struct VqvaeBatch {
  int batch = 0;
  int size = 0;                      // K
  std::vector<std::uint8_t> state;   // B K^3, BlockState
  std::vector<float> sdf;            // B K^3, voxel units in [-T, T]
};

// Packs blocks (all of size K) into a batch. Throws FormatError on mixed sizes.
VqvaeBatch makeVqvaeBatch(const std::vector<LocalBlock>& blocks);

// Batch means of one step (train or eval).
struct VqvaeStats {
  double loss = 0;          // equation (1)
  double ce = 0;            // state cross-entropy (nats per voxel)
  double commitment = 0;    // β-weighted
  double sdf_l1 = 0;        // voxel units (the head's scaled output times T)
  double accuracy = 0;      // state accuracy over all voxels
  double perplexity = 0;    // exp(entropy) of the batch's code usage
  int dead_restarts = 0;    // codes restarted in this step (training only)
};

// A decoded batch.
struct VqvaeReconstruction {
  std::vector<std::uint8_t> state;   // B K^3, argmax of the state head
  std::vector<float> sdf;            // B K^3, voxel units (zeros without the SDF head)
  std::vector<std::int64_t> codes;   // B (K/4)^3 code indices, x fastest
};

// Thread-safety: one thread at a time per instance (as LdmModel).
class VqvaeModel {
 public:
  // K must be a multiple of 4, T the blocks' SDF truncation. device: Device::kCpu or kCuda
  // (ConfigError when cuda is asked for and unavailable). `seed` fixes the initial
  // weights and the dead-code restarts.
  VqvaeModel(const VqvaeConfig& cfg, int block_size, int sdf_truncation,
             Device device = Device::kCpu, std::uint64_t seed = 0);
  ~VqvaeModel();
  VqvaeModel(VqvaeModel&&) noexcept;
  VqvaeModel& operator=(VqvaeModel&&) noexcept;

  const VqvaeConfig& config() const;
  int blockSize() const;
  int latentSize() const;            // K / 4
  std::int64_t parameterCount() const;
  std::int64_t step() const;         // optimiser steps taken
  // 2 x multiply-adds of the convolutions for one block (benchmarks: GFLOP/s).
  double encoderFlops() const;
  double decoderFlops() const;       // decoder and heads

  // One Adam step on the batch, then the EMA codebook update and dead-code restarts.
  // Data parallel (setDataParallel): the batch is this rank's share; the gradients are
  // averaged, the codebook's EMA statistics summed, its initialisation and dead-code
  // restarts drawn from every rank's encoder outputs, and the stats are the group's.
  VqvaeStats trainStep(const VqvaeBatch& batch);
  // Trains as one rank of `dp` from now on (nullptr: alone). Not owned.
  void setDataParallel(const DataParallel* dp);
  // Losses and metrics without any update (eval mode).
  VqvaeStats evaluate(const VqvaeBatch& batch) const;
  VqvaeReconstruction reconstruct(const VqvaeBatch& batch) const;
  // z_e before quantisation: B x D x (K/4)^3, channel-major per block, x fastest.
  std::vector<float> encode(const VqvaeBatch& batch) const;
  // z_q, the quantised latent (the LDM's z_0): same layout as encode().
  std::vector<float> encodeQuantised(const VqvaeBatch& batch) const;
  // Decodes `batch` latents of B x D x (K/4)^3 values (e.g. sampled by the LDM): each
  // cell is quantised to its nearest code first, then decoded; `codes` are those codes.
  VqvaeReconstruction decodeLatents(const std::vector<float>& latents, int batch) const;
  // Perplexity of the codebook's EMA usage (exp of the entropy of the EMA counts).
  double codebookPerplexity() const;

  // Checkpoint: weights, EMA codebook state, optimiser state, step and `extra_json`
  // (the trainer's resolved config), one file written atomically.
  void save(const std::filesystem::path& file, const std::string& extra_json = "{}") const;
  // Weights only (float16 parameters, buffers as they are, no optimiser): what a
  // shipped model holds. load() reads both kinds.
  void saveWeights(const std::filesystem::path& file, const std::string& extra_json = "{}") const;
  // Restores a checkpoint of a model of the same shape; returns its extra_json.
  // Throws IoError / FormatError naming the file.
  std::string load(const std::filesystem::path& file);
  // The extra_json of a checkpoint without building a model.
  static std::string readCheckpointExtra(const std::filesystem::path& file);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxscene
