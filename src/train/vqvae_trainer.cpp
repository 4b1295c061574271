// The training loop and evaluation over the VqvaeModel interface (no torch here).
#include "voxscene/train/vqvae_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>

#include <spdlog/spdlog.h>

#include "voxscene/blocks/block_shard.h"
#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/model/ldm_sampling.h"
#include "voxscene/model/model_package.h"
#include "voxscene/train/training_run.h"
#include "voxscene/util/progress.h"

namespace voxscene {

namespace {

namespace fs = std::filesystem;

Json modelKey(const ProjectConfig& cfg, const BlockSetConfig& bc) {
  return Json{{"block_size", bc.size},
              {"sdf_truncation", bc.sdf_truncation},
              {"vqvae", withoutKeys(configToJson(cfg)["vqvae"], {"steps", "checkpoint_every", "log_every", "batch_size"})}};
}

}  // namespace

VqvaeTrainResult trainVqvae(const VqvaeTrainOptions& opt) {
  const BlockDataset data = BlockDataset::open(opt.data);
  const BlockSetConfig& bc = data.config();
  const VqvaeConfig& vc = opt.config.vqvae;
  const std::int64_t steps = opt.steps >= 0 ? opt.steps : vc.steps;
  const int B = opt.batch > 0 ? opt.batch : vc.batch_size;
  std::vector<std::size_t> train = data.indicesOfSplit("train");
  if (train.empty()) {
    // A cache made without a split file: every block trains.
    for (std::size_t i = 0; i < data.size(); ++i)
      if (data.record(i).split.empty()) train.push_back(i);
  }
  if (train.empty()) throw ConfigError(opt.data.string() + ": no train blocks");

  const fs::path ckpt = opt.out / "checkpoint.pt";
  const Json key = modelKey(opt.config, bc);
  const DataParallel group(opt.parallel);
  const bool main_rank = group.isMain();
  const int W = group.worldSize();
  VqvaeModel model(vc, bc.size, bc.sdf_truncation, opt.device, opt.seed);
  model.setDataParallel(&group);
  VqvaeTrainResult res;
  startRun(model, res, opt.resume, ckpt, key, opt.config, opt.out, train.size(), opt.command_line, main_rank);
  const Json extra{{"model", key}, {"config", configToJson(opt.config)}, {"data", opt.data.string()},
                   {"seed", opt.seed}};
  const std::string extra_s = extra.dump();

  spdlog::info("VQ-VAE: {} parameters, K = {} -> {}^3 x {}, {} codes; {} train blocks, batch {}{}, steps {} -> {}",
               res.parameters, bc.size, model.latentSize(), vc.code_dim, vc.codebook_size, train.size(), B,
               W > 1 ? fmt::format(" a rank x {} ranks", W) : "", res.first_step, steps);

  std::ofstream log;  // the main rank's
  if (main_rank) openTrainingLog(log, opt.out);

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  SampleStream stream(train, opt.seed);
  Progress progress("train-vqvae steps", static_cast<std::size_t>(std::max<std::int64_t>(0, steps - res.first_step)),
                    5.0);
  double ema_loss = -1;
  while (model.step() < steps) {
    if (group.anyRank(opt.stop && opt.stop->load(), "the stop check")) {
      res.interrupted = true;
      spdlog::warn("stopped at step {}: saving", model.step());
      break;
    }
    std::vector<LocalBlock> blocks;
    blocks.reserve(B);
    for (std::size_t i : stream.share(model.step(), B, group.rank(), W)) blocks.push_back(data.read(i));
    res.last = model.trainStep(makeVqvaeBatch(blocks));
    progress.step();
    ema_loss = ema_loss < 0 ? res.last.loss : 0.95 * ema_loss + 0.05 * res.last.loss;
    const std::int64_t st = model.step();
    if (main_rank && (st % vc.log_every == 0 || st == steps)) {
      const double el = elapsed();
      const double sps = (st - res.first_step) * B * W / std::max(el, 1e-9);
      const Json line{{"step", st},
                      {"loss", res.last.loss},
                      {"ce", res.last.ce},
                      {"commitment", res.last.commitment},
                      {"sdf_l1", res.last.sdf_l1},
                      {"accuracy", res.last.accuracy},
                      {"perplexity", res.last.perplexity},
                      {"codebook_perplexity", model.codebookPerplexity()},
                      {"dead_restarts", res.last.dead_restarts},
                      {"samples_per_s", sps},
                      {"elapsed_s", el}};
      appendTrainingLog(log, line, opt.out);
      spdlog::info("step {}/{}: loss {:.4f} (avg {:.4f}) ce {:.4f} sdf_l1 {:.3f} acc {:.4f} ppl {:.1f} ({:.1f} samples/s)",
                   st, steps, res.last.loss, ema_loss, res.last.ce, res.last.sdf_l1, res.last.accuracy,
                   res.last.perplexity, sps);
    }
    if (main_rank && st % vc.checkpoint_every == 0) model.save(ckpt, extra_s);
  }
  if (main_rank) model.save(ckpt, extra_s);
  progress.done();
  res.last_step = model.step();
  res.seconds = elapsed();
  const double done = static_cast<double>(res.last_step - res.first_step);
  res.steps_per_s = res.seconds > 0 ? done / res.seconds : 0;
  res.samples_per_s = res.steps_per_s * B * W;
  res.codebook_perplexity = model.codebookPerplexity();
  if (main_rank) spdlog::info("saved {} at step {}", ckpt.string(), res.last_step);
  return res;
}

VqvaeEvalResult evalVqvae(const fs::path& run, const fs::path& data_dir, const std::string& split,
                          Device device, int batch, std::size_t max_blocks) {
  if (isModelPackage(run)) verifyModelPackage(run);
  const BlockDataset data = BlockDataset::open(data_dir);
  const BlockSetConfig& bc = data.config();
  VqvaeModel model = loadVqvaeRun(run, bc, device);  // a run folder, a package or a checkpoint
  const VqvaeConfig& vq_cfg = model.config();
  std::vector<std::size_t> idx = data.indicesOfSplit(split);
  if (idx.empty()) throw ConfigError(data_dir.string() + ": no blocks of split '" + split + "'");
  if (max_blocks > 0 && idx.size() > max_blocks) idx.resize(max_blocks);

  const auto t0 = std::chrono::steady_clock::now();
  double inter = 0, uni = 0, ctx_ok = 0, ctx_n = 0, ok = 0, n = 0, l1 = 0;
  std::vector<double> usage(vq_cfg.codebook_size, 0.0);
  Progress progress("eval-vqvae blocks", idx.size(), 5.0);
  const int B = std::max(1, batch);
  for (std::size_t i0 = 0; i0 < idx.size(); i0 += B) {
    std::vector<LocalBlock> blocks;
    for (std::size_t i = i0; i < std::min(idx.size(), i0 + B); ++i) blocks.push_back(data.read(idx[i]));
    const VqvaeBatch vb = makeVqvaeBatch(blocks);
    const VqvaeReconstruction r = model.reconstruct(vb);
    for (std::size_t v = 0; v < vb.state.size(); ++v) {
      const int t = vb.state[v], p = r.state[v];
      inter += (t == 2 && p == 2);
      uni += (t == 2 || p == 2);
      if (t == 1) {
        ctx_n += 1;
        ctx_ok += (p == 1);
      }
      ok += (t == p);
      n += 1;
      if (vq_cfg.sdf_head) l1 += std::abs(r.sdf[v] - vb.sdf[v]);
    }
    for (auto c : r.codes) usage[static_cast<std::size_t>(c)] += 1;
    progress.step(blocks.size());
  }
  progress.done();
  VqvaeEvalResult res;
  res.blocks = idx.size();
  res.target_iou = uni > 0 ? inter / uni : 1.0;
  res.context_accuracy = ctx_n > 0 ? ctx_ok / ctx_n : 1.0;
  res.state_accuracy = n > 0 ? ok / n : 0.0;
  res.sdf_l1 = n > 0 ? l1 / n : 0.0;
  const double total = std::accumulate(usage.begin(), usage.end(), 0.0);
  double h = 0;
  for (double u : usage)
    if (u > 0) h -= (u / total) * std::log(u / total);
  res.perplexity = std::exp(h);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace voxscene
