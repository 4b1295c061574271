// The anchor-conditioned latent diffusion model (Method, "Anchor Conditions" and
// "Denoising process").
//
// Latent: the VQ-VAE's quantised latent z_q of a K^3 block, D x (K/4)^3, divided by
// a latent scale (its standard deviation over the first training batch, stored in
// the checkpoint) so the diffusion runs at unit variance.
// Conditions (model/ldm_conditions.h): c_gen, c_p and the spatial c_t (2 N_c + 3
// channels at K^3) go through a 3D convolutional down-sampling network (two stride-2
// convolutions) to (K/4)^3 and are concatenated with the noisy latent and the
// category one-hot y_i broadcast over the latent grid.
// Network: a 3D U-Net over `levels` resolutions with residual blocks (GroupNorm,
// SiLU, 3^3 convolutions, the timestep embedding added in between), self-attention
// at the coarsest level, skip connections; it predicts the velocity
//     u_t = sqrt(ᾱ_t) ε - sqrt(1 - ᾱ_t) z_0.
// Training: DDPM forward process (T steps, cosine or linear β), MSE to u_t, AdamW,
// an EMA copy of the weights (used for sampling). Samplers: DDIM (η = 0, any number
// of steps) and ancestral DDPM over all T steps; the noise comes from a generator
// seeded per call, so a seed fixes the sample on any thread count.
//
// torch stays behind this interface (one translation unit: src/model/ldm.cpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "voxscene/config.h"
#include "voxscene/model/data_parallel.h"
#include "voxscene/model/ldm_conditions.h"
#include "voxscene/util/device.h"

namespace voxscene {

struct LdmShape {
  int block_size = 32;       // K
  int latent_channels = 8;   // D (the VQ-VAE's code_dim)
  int num_classes = 1;       // N_c
  int latentSize() const { return block_size / 4; }
  std::size_t latentValues() const {
    const std::size_t k = static_cast<std::size_t>(latentSize());
    return static_cast<std::size_t>(latent_channels) * k * k * k;
  }
};

struct LdmStats {
  double loss = 0;   // MSE to the velocity target, per latent value
};

// Thread-safety: one thread at a time per instance. sample() and evaluate() are const
// but switch the network to eval mode and run it, so two threads must not share one
// model (`generate --jobs N` loads one LdmRun per worker); instances are independent.
class LdmModel {
 public:
  // Throws ConfigError for a bad config, K not a multiple of 4 or an unavailable device.
  LdmModel(const LdmConfig& cfg, const LdmShape& shape, Device device = Device::kCpu, std::uint64_t seed = 0);
  ~LdmModel();
  LdmModel(LdmModel&&) noexcept;
  LdmModel& operator=(LdmModel&&) noexcept;

  const LdmConfig& config() const;
  const LdmShape& shape() const;
  std::int64_t parameterCount() const;
  std::int64_t step() const;
  // Multiply-adds x 2 of one U-Net evaluation for one block (the condition network,
  // run once per sample, is counted separately).
  double unetFlops() const;
  double conditionFlops() const;

  // The latent scale (set once, before the first step; 0 = not set yet).
  float latentScale() const;
  void setLatentScale(float scale);

  // One AdamW step on B samples: `z0` holds B x latentValues() (unscaled VQ latents,
  // block-major); conditions.size() = B. Updates the EMA weights.
  // Data parallel (setDataParallel): these are this rank's B of the group's N·B
  // samples; the timesteps and noise are drawn for all N·B (so the global generator
  // stays the same on every rank) and this rank's rows taken, the gradients averaged
  // over the ranks, and the loss returned is the group's mean.
  LdmStats trainStep(const std::vector<BlockConditions>& conditions, const std::vector<float>& z0);
  // Trains as one rank of `dp` from now on (nullptr: alone). Not owned; it must outlive
  // the training steps.
  void setDataParallel(const DataParallel* dp);
  // The same loss without an update, at timesteps and noise drawn from `seed`.
  LdmStats evaluate(const std::vector<BlockConditions>& conditions, const std::vector<float>& z0,
                    std::uint64_t seed) const;
  // Samples one latent per condition (B x latentValues(), unscaled), with the EMA
  // weights. steps (DDIM only) in [1, T]. The noise of sample b
  // comes from its own generator seeded with seeds[b]: deterministic per seed.
  std::vector<float> sample(const std::vector<BlockConditions>& conditions, const std::vector<std::uint64_t>& seeds,
                            Sampler sampler, int steps) const;

  // Checkpoint: weights, EMA weights, AdamW state, step, latent scale and extra_json,
  // written atomically.
  void save(const std::filesystem::path& file, const std::string& extra_json = "{}") const;
  // The EMA weights only (float16 parameters, buffers as they are, no optimiser): what
  // a shipped model holds. load() reads both kinds; from weights only, the training
  // and the EMA weights both start from them.
  void saveWeights(const std::filesystem::path& file, const std::string& extra_json = "{}") const;
  std::string load(const std::filesystem::path& file);
  static std::string readCheckpointExtra(const std::filesystem::path& file);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxscene
