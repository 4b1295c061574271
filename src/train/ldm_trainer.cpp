// The LDM's training loop and evaluation over the model interfaces (no torch here).
#include "voxscene/train/ldm_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>

#include <spdlog/spdlog.h>

#include "voxscene/blocks/block_shard.h"
#include "voxscene/blocks/blocks_job.h"
#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/model/ldm.h"
#include "voxscene/model/ldm_sampling.h"
#include "voxscene/train/training_run.h"
#include "voxscene/model/vqvae.h"
#include "voxscene/synth/noise.h"
#include "voxscene/util/progress.h"
#include "voxscene/util/random.h"
#include "voxscene/voxel/room_voxelizer.h"

namespace voxscene {

namespace {

namespace fs = std::filesystem;

// What must match between a checkpoint and a resumed run: the model's shape and
// everything that changes what it learns.
Json modelKey(const ProjectConfig& cfg, const BlockSetConfig& bc, const std::vector<std::string>& classes,
              int latent_channels) {
  const Json c = configToJson(cfg);
  return Json{{"block_size", bc.size},
              {"voxel_size", bc.voxel_size},
              {"shift_extent", c["block"]["shift_extent"]},
              {"class_names", classes},
              {"latent_channels", latent_channels},
              {"ldm", withoutKeys(c["ldm"], {"steps", "checkpoint_every", "log_every", "batch_size", "sampler",
                                             "sample_steps"})}};
}

// The cached block moved by δ_l: voxel a of the result is voxel a + δ_l of the block,
// clamped to the block (the cache has no margin beyond it).
LocalBlock shiftBlock(const LocalBlock& b, const glm::ivec3& d) {
  if (d == glm::ivec3(0)) return b;
  LocalBlock o = b;
  const int K = b.size;
  for (int c = 0; c < K; ++c)
    for (int y = 0; y < K; ++y)
      for (int a = 0; a < K; ++a) {
        const std::size_t src = b.offset(std::clamp(a + d.x, 0, K - 1), std::clamp(y + d.y, 0, K - 1),
                                         std::clamp(c + d.z, 0, K - 1));
        const std::size_t dst = o.offset(a, y, c);
        o.state[dst] = b.state[src];
        o.cls[dst] = b.cls[src];
        o.instance[dst] = b.instance[src];
        o.sdf_sq[dst] = b.sdf_sq[src];
      }
  return o;
}

glm::ivec3 uniformShift(Rng& rng, const glm::ivec3& E) {
  glm::ivec3 d;
  for (int a = 0; a < 3; ++a) d[a] = libstdcxx::uniformInt(rng, -E[a], E[a]);
  return d;
}

// The records of each scene, by object index.
using SceneObjects = std::map<std::string, std::map<int, const BlockRecord*>>;
SceneObjects sceneObjects(const BlockDataset& data) {
  SceneObjects s;
  for (const auto& r : data.records()) s[r.scene_id][r.object] = &r;
  return s;
}

struct TrainingItem {
  LocalBlock block;  // shifted
  BlockConditions cond;
};

TrainingItem makeTrainingItem(const BlockDataset& data, const SceneObjects& scenes, std::size_t index,
                              const ProjectConfig& cfg, const LdmClasses& classes, Rng& rng) {
  const BlockRecord& rec = data.record(index);
  const LdmConfig& lc = cfg.ldm;
  const glm::ivec3 E = cfg.block.shift_extent;
  const glm::ivec3 dl = lc.anchor_shift ? uniformShift(rng, E) : glm::ivec3(0);
  const glm::ivec3 d = lc.anchor_shift ? uniformShift(rng, E) : glm::ivec3(0);
  TrainingItem item;
  item.block = shiftBlock(data.read(index), dl);
  ConditionInputs in;
  in.lattice.frame = rec.box;
  in.lattice.shift = dl;
  in.lattice.size = item.block.size;
  in.lattice.voxel_size = data.config().voxel_size;
  in.num_classes = classes.objectClasses();
  in.expand = E;
  in.cls = &item.block.cls;
  in.instance = &item.block.instance;
  std::map<std::int32_t, bool> generated;
  const auto& objs = scenes.at(rec.scene_id);
  for (const auto& [obj, r] : objs) {
    if (obj == rec.object) continue;
    const bool is_pending = libstdcxx::bernoulli(rng, lc.mask_prob);
    generated[obj + 1] = !is_pending;
    if (is_pending && lc.pending) in.pending.push_back(ClassBox{r->box, r->cls});
  }
  in.generated = [&generated](std::int32_t id) {
    const auto it = generated.find(id);
    return it != generated.end() && it->second;
  };
  in.target.box = rec.box;
  in.target.box.position = rec.box.toWorld(glm::vec3(d) * data.config().voxel_size);
  in.target.cls = rec.cls;
  item.cond = rasteriseConditions(in);
  return item;
}

// Items and latents of a list of block indices; `rng_seed` seeds the policy draws,
// sample j drawing as position first + j of its batch (a rank's share starts there).
struct Batch {
  std::vector<BlockConditions> cond;
  std::vector<float> z0;
};
Batch makeBatch(const BlockDataset& data, const SceneObjects& scenes, const std::vector<std::size_t>& idx,
                const ProjectConfig& cfg, const LdmClasses& classes, const VqvaeModel& vq, std::uint64_t rng_seed,
                std::size_t first = 0) {
  Batch b;
  std::vector<LocalBlock> blocks;
  for (std::size_t j = 0; j < idx.size(); ++j) {
    Rng rng(rng_seed * 0x9E3779B97F4A7C15ull + first + j);
    TrainingItem it = makeTrainingItem(data, scenes, idx[j], cfg, classes, rng);
    b.cond.push_back(std::move(it.cond));
    blocks.push_back(std::move(it.block));
  }
  b.z0 = vq.encodeQuantised(makeVqvaeBatch(blocks));
  return b;
}

std::vector<std::size_t> splitOrAll(const BlockDataset& data, const std::string& split) {
  std::vector<std::size_t> idx = data.indicesOfSplit(split);
  if (idx.empty() && split == "train")
    for (std::size_t i = 0; i < data.size(); ++i)
      if (data.record(i).split.empty()) idx.push_back(i);
  return idx;
}

}  // namespace

LdmTrainResult trainLdm(const LdmTrainOptions& opt) {
  const BlockDataset data = BlockDataset::open(opt.data);
  const BlockSetConfig& bc = data.config();
  const LdmClasses classes = LdmClasses::of(data, opt.data);
  const LdmConfig& lc = opt.config.ldm;
  const std::int64_t steps = opt.steps >= 0 ? opt.steps : lc.steps;
  const int B = opt.batch > 0 ? opt.batch : lc.batch_size;
  const std::vector<std::size_t> train = splitOrAll(data, "train");
  if (train.empty()) throw ConfigError(opt.data.string() + ": no train blocks");
  std::vector<std::size_t> val = data.indicesOfSplit("val");
  const VqvaeModel vq = loadVqvaeRun(opt.vqvae, bc, opt.device);
  const SceneObjects scenes = sceneObjects(data);

  const fs::path ckpt = opt.out / "checkpoint.pt";
  const Json key = modelKey(opt.config, bc, classes.names, vq.config().code_dim);
  LdmShape shape{bc.size, vq.config().code_dim, classes.objectClasses()};
  const DataParallel group(opt.parallel);
  const bool main_rank = group.isMain();
  const int W = group.worldSize(), rank = group.rank();
  // Validation: four of the group's batches, in batches of the group's size (what one
  // process of batch W·B sees).
  const int VB = B * W;
  if (val.size() > static_cast<std::size_t>(4 * VB)) val.resize(static_cast<std::size_t>(4 * VB));
  LdmModel model(lc, shape, opt.device, opt.seed);
  model.setDataParallel(&group);
  LdmTrainResult res;
  startRun(model, res, opt.resume, ckpt, key, opt.config, opt.out, train.size(), opt.command_line, main_rank);
  const Json extra{{"model", key},
                   {"config", configToJson(opt.config)},
                   {"data", fs::absolute(opt.data).lexically_normal().string()},
                   {"vqvae", fs::absolute(opt.vqvae).lexically_normal().string()},
                   {"seed", opt.seed}};
  const std::string extra_s = extra.dump();

  const std::size_t N = train.size();
  if (model.latentScale() <= 0.f) {
    // Unit variance for the diffusion: the std of z_q over one batch of the stream.
    std::vector<std::size_t> first(train.begin(), train.begin() + std::min<std::size_t>(N, 64));
    const Batch b = makeBatch(data, scenes, first, opt.config, classes, vq, opt.seed);
    double s = 0, s2 = 0;
    for (float v : b.z0) {
      s += v;
      s2 += double(v) * v;
    }
    const double n = static_cast<double>(b.z0.size());
    model.setLatentScale(static_cast<float>(std::sqrt(std::max(1e-12, s2 / n - (s / n) * (s / n)))));
  }
  res.latent_scale = model.latentScale();
  spdlog::info("LDM: {} parameters, {:.2f} GFLOP per U-Net step + {:.2f} condition GFLOP per block; K = {}, "
               "latent {} x {}^3 (scale {:.3f}), {} classes; {} train blocks, batch {}{}, steps {} -> {}",
               res.parameters, model.unetFlops() / 1e9, model.conditionFlops() / 1e9, bc.size, shape.latent_channels,
               shape.latentSize(), res.latent_scale, shape.num_classes, N, B,
               W > 1 ? fmt::format(" a rank x {} ranks", W) : "", res.first_step, steps);

  std::ofstream log;  // the main rank's
  if (main_rank) openTrainingLog(log, opt.out);
  auto valLoss = [&]() -> double {
    if (val.empty()) return -1;
    double sum = 0;
    int n = 0;
    for (std::size_t i0 = 0; i0 < val.size(); i0 += VB, ++n) {
      std::vector<std::size_t> idx(val.begin() + i0, val.begin() + std::min(val.size(), i0 + VB));
      const Batch b = makeBatch(data, scenes, idx, opt.config, classes, vq, 7777 + i0);
      sum += model.evaluate(b.cond, b.z0, 4242 + i0).loss;
    }
    return sum / std::max(1, n);
  };

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  SampleStream stream(train, opt.seed);
  Progress progress("train-ldm steps", static_cast<std::size_t>(std::max<std::int64_t>(0, steps - res.first_step)), 5.0);
  double sum_loss = 0;
  int n_loss = 0;
  while (model.step() < steps) {
    if (group.anyRank(opt.stop && opt.stop->load(), "the stop check")) {
      res.interrupted = true;
      spdlog::warn("stopped at step {}: saving", model.step());
      break;
    }
    const Batch b = makeBatch(data, scenes, stream.share(model.step(), B, rank, W), opt.config, classes, vq,
                              opt.seed * 1000003ull + static_cast<std::uint64_t>(model.step()),
                              static_cast<std::size_t>(rank) * B);
    sum_loss += model.trainStep(b.cond, b.z0).loss;
    ++n_loss;
    progress.step();
    const std::int64_t st = model.step();
    const bool ckpt_now = st % lc.checkpoint_every == 0;
    if (st % lc.log_every == 0 || st == steps || ckpt_now) {
      const double el = elapsed();
      res.loss = sum_loss / n_loss;
      Json line{{"step", st}, {"loss", res.loss}, {"samples_per_s", (st - res.first_step) * B * W / std::max(el, 1e-9)},
                {"elapsed_s", el}};
      if (main_rank) {  // the other ranks hold the same weights: one validates and logs
        if (ckpt_now) line["val_loss"] = valLoss();
        appendTrainingLog(log, line, opt.out);
        spdlog::info("step {}/{}: loss {:.4f}{} ({:.1f} samples/s)", st, steps, res.loss,
                     ckpt_now ? fmt::format(" val {:.4f}", line["val_loss"].get<double>()) : "",
                     line["samples_per_s"].get<double>());
      }
      sum_loss = 0;
      n_loss = 0;
    }
    if (main_rank && ckpt_now) model.save(ckpt, extra_s);
  }
  if (main_rank) model.save(ckpt, extra_s);
  progress.done();
  res.last_step = model.step();
  res.seconds = elapsed();
  res.steps_per_s = res.seconds > 0 ? (res.last_step - res.first_step) / res.seconds : 0;
  res.samples_per_s = res.steps_per_s * B * W;
  if (main_rank) {
    res.val_loss = valLoss();
    spdlog::info("saved {} at step {}", ckpt.string(), res.last_step);
  }
  return res;
}

LdmEvalResult evalLdm(const LdmEvalOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const LdmRun run = LdmRun::load(opt.run, opt.vqvae, opt.device);
  const BlockDataset data = BlockDataset::open(opt.data);
  const BlockSetConfig& bc = data.config();
  const LdmClasses classes = LdmClasses::of(data, opt.data);
  run.checkCompatible(bc, classes, opt.data.string());
  const ProjectConfig& cfg = run.config;
  NoiseProfile profile;
  profile.name = "exact";
  if (opt.profile != "exact") {
    bool found = false;
    for (const auto& p : loadNoiseProfiles(opt.noise_profiles))
      if (p.name == opt.profile) {
        profile = p;
        found = true;
      }
    if (!found) throw ConfigError(opt.noise_profiles.string() + ": no noise profile '" + opt.profile + "'");
  }
  const fs::path rooms = opt.rooms.empty() ? data.roomsDir() : opt.rooms;
  if (rooms.empty()) throw ConfigError(opt.data.string() + "/index.json names no rooms folder: give rooms (the voxelized rooms the blocks came from)");
  std::vector<std::size_t> idx = data.indicesOfSplit(opt.split);
  if (idx.empty()) throw ConfigError(opt.data.string() + ": no blocks of split '" + opt.split + "'");
  if (opt.max_blocks > 0 && idx.size() > opt.max_blocks) idx.resize(opt.max_blocks);
  std::map<std::string, std::vector<int>> targets;  // scene -> objects to evaluate
  for (std::size_t i : idx) targets[data.record(i).scene_id].push_back(data.record(i).object);

  LdmEvalResult res;
  res.profile = profile.name;
  res.sampler = opt.sampler.value_or(cfg.ldm.sampler);
  res.steps = opt.steps > 0 ? opt.steps : cfg.ldm.sample_steps;
  double iou_sum = 0, inter_all = 0, union_all = 0, gen_all = 0, on_ctx = 0;
  std::size_t empty = 0;
  Progress progress("eval-ldm objects", idx.size(), 5.0);
  std::vector<ObjectRequest> pending_requests;
  std::vector<std::vector<std::uint8_t>> truths;
  auto flush = [&] {
    if (pending_requests.empty()) return;
    const std::vector<ObjectSample> out = run.sampleObjects(pending_requests, res.sampler, res.steps);
    for (std::size_t j = 0; j < out.size(); ++j) {
      const auto& truth = truths[j];
      const auto& gen = out[j].state;
      double in = 0, un = 0, g = 0, oc = 0;
      for (std::size_t v = 0; v < gen.size(); ++v) {
        const bool a = gen[v] == kBlockTarget, b = truth[v] == kBlockTarget;
        in += a && b;
        un += a || b;
        g += a;
        oc += a && pending_requests[j].cond.gen[v] >= 0;
      }
      iou_sum += un > 0 ? in / un : 0.0;
      inter_all += in;
      union_all += un;
      gen_all += g;
      on_ctx += oc;
      empty += g == 0;
    }
    progress.step(out.size());
    pending_requests.clear();
    truths.clear();
  };
  std::uint64_t scene_no = 0;
  for (const auto& [scene, objs] : targets) {
    const fs::path folder = rooms / scene;
    const RoomBlockSource room = readRoomBlockSource(folder);
    std::vector<Box> boxes;
    for (const auto& o : room.objects) boxes.push_back(o.box);
    const std::vector<Box> noisy = applyNoise(boxes, profile, opt.seed * 7919ull + libstdcxx::stringHash(scene));
    ++scene_no;
    for (int obj : objs) {
      std::size_t i = 0;
      while (i < room.objects.size() && room.objects[i].index != obj) ++i;
      if (i == room.objects.size())
        throw FormatError((folder / "objects.json").string() + ": no object " + std::to_string(obj));
      Rng rng(opt.seed * 0x9E3779B97F4A7C15ull + libstdcxx::stringHash(scene) * 31 + obj);
      std::vector<std::int32_t> generated;
      std::vector<ClassBox> pending;
      for (std::size_t j = 0; j < room.objects.size(); ++j) {
        if (j == i) continue;
        const bool p = libstdcxx::bernoulli(rng, cfg.ldm.mask_prob);
        if (!p) generated.push_back(room.objects[j].index + 1);
        else if (cfg.ldm.pending)
          pending.push_back(ClassBox{noisy[j], classes.classOf(room.objects[j].category)});
      }
      ClassBox target{noisy[i], classes.classOf(room.objects[i].category)};
      LocalBlockOptions lo;
      lo.size = bc.size;
      lo.sdf_truncation = bc.sdf_truncation;
      const LocalBlock block = extractLocalBlock(room.grid, target.box, obj, lo);
      ObjectRequest rq = run.request(block, target, pending,
                                     [&generated](std::int32_t id) {
                                       return std::find(generated.begin(), generated.end(), id) != generated.end();
                                     },
                                     opt.seed * 1000003ull + scene_no * 1009 + static_cast<std::uint64_t>(obj));
      truths.push_back(block.state);
      pending_requests.push_back(std::move(rq));
      if (pending_requests.size() >= static_cast<std::size_t>(std::max(1, opt.batch))) flush();
    }
  }
  flush();
  progress.done();
  res.objects = idx.size();
  res.gt_iou = res.objects ? iou_sum / res.objects : 0;
  res.gt_iou_pooled = union_all > 0 ? inter_all / union_all : 0;
  res.empty_rate = res.objects ? static_cast<double>(empty) / res.objects : 0;
  res.context_overlap = gen_all > 0 ? on_ctx / gen_all : 0;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.seconds_per_object = res.objects ? res.seconds / res.objects : 0;
  return res;
}

}  // namespace voxscene
