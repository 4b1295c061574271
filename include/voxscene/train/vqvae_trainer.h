// Training and evaluation of the VQ-VAE over a block cache (`voxscene blocks` output).
//
// Run folder RUN:
//   checkpoint.pt   weights, EMA codebook, Adam state, step and the resolved config
//                   (VqvaeModel::save; written atomically every `checkpoint_every`
//                   steps, at the end and when stopped)
//   config.json     the resolved config
//   log.jsonl       one JSON object per `log_every` steps: step, loss, ce, commitment,
//                   sdf_l1 (voxels), accuracy, perplexity (batch), codebook_perplexity
//                   (EMA), dead_restarts, samples_per_s, elapsed_s
// Sample order: the train split, reshuffled every epoch by a generator seeded with
// (seed, epoch); sample s of the stream is position s mod N of epoch s / N, so a
// resumed run continues the very same stream.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

#include "voxscene/config.h"
#include "voxscene/io/json_io.h"
#include "voxscene/model/vqvae.h"
#include "voxscene/util/device.h"

namespace voxscene {

struct VqvaeTrainOptions {
  ProjectConfig config;               // resolved; config.vqvae drives the model
  std::filesystem::path data;         // block folder
  std::filesystem::path out;          // run folder
  std::int64_t steps = -1;            // total steps to reach (-1: config.vqvae.steps)
  int batch = -1;                     // -1: config.vqvae.batch_size
  bool resume = false;                // continue from out/checkpoint.pt
  std::string command_line;           // recorded in RUN/commands.txt once the run has started
  Device device = Device::kCpu;
  std::uint64_t seed = 0;
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT): save and return
  // One rank of a data-parallel group (model/data_parallel.h): `batch` is per rank, every
  // rank reads its share of each batch of the stream, the main rank writes
  // checkpoint.pt, config.json and log.jsonl, every rank resumes from checkpoint.pt.
  DataParallelOptions parallel;
};

struct VqvaeTrainResult {
  std::int64_t first_step = 0, last_step = 0;  // steps before and after this run
  std::size_t train_blocks = 0;
  double seconds = 0, steps_per_s = 0, samples_per_s = 0;
  VqvaeStats last;                             // stats of the last step
  double codebook_perplexity = 0;
  bool interrupted = false;
  std::int64_t parameters = 0;
};

// Throws ConfigError when the data has no train blocks, or when resuming from a
// checkpoint whose model config differs (naming the key).
VqvaeTrainResult trainVqvae(const VqvaeTrainOptions& opt);
// The result as train-vqvae prints it (the last step's stats as loss, accuracy, sdf_l1,
// perplexity).
Json toJson(const VqvaeTrainResult& r);

struct VqvaeEvalResult {
  std::size_t blocks = 0;
  double target_iou = 0;        // IoU of predicted vs true τ = 2 voxels, pooled over blocks
  double context_accuracy = 0;  // share of true τ = 1 voxels predicted as 1
  double state_accuracy = 0;    // share of all voxels with the right state
  double sdf_l1 = 0;            // mean |SDF error|, voxel units (0 without the SDF head)
  double perplexity = 0;        // of the code usage over all evaluated latent cells
  double seconds = 0;
};

// Evaluates a VQ-VAE on one split of the blocks (`max_blocks` 0: all): `run` is a
// train-vqvae run folder, a model package (its vqvae.pt, verified first) or a checkpoint.
VqvaeEvalResult evalVqvae(const std::filesystem::path& run, const std::filesystem::path& data,
                          const std::string& split = "val", Device device = Device::kCpu, int batch = 16,
                          std::size_t max_blocks = 0);
// The result as eval-vqvae prints it (one key a field).
Json toJson(const VqvaeEvalResult& r);

}  // namespace voxscene
