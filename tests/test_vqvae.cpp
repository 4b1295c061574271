#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <map>

#include "test_scratch.h"
#include "voxscene/blocks/block_shard.h"
#include "voxscene/blocks/local_block.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/model/vqvae.h"
#include "voxscene/train/vqvae_trainer.h"
#include "voxscene/util/runtime.h"

using namespace voxscene;

namespace {

// K = 8: a target cube [lo, lo + 3]^3 and one context wall (floor or x = 0 side).
LocalBlock syntheticBlock(int lo, bool floor) {
  const int K = 8;
  LocalBlock b;
  b.size = K;
  b.target_instance = 1;
  b.state.assign(K * K * K, kBlockFree);
  for (int c = 0; c < K; ++c)
    for (int bb = 0; bb < K; ++bb)
      for (int a = 0; a < K; ++a) {
        const std::size_t i = b.offset(a, bb, c);
        if (a >= lo && a < lo + 4 && bb >= lo && bb < lo + 4 && c >= lo && c < lo + 4)
          b.state[i] = kBlockTarget;
        else if ((floor && bb == 0) || (!floor && a == 0))
          b.state[i] = kBlockContext;
      }
  b.cls.assign(b.state.size(), -1);
  b.instance.assign(b.state.size(), 0);
  b.sdf_sq = targetSignedSquaredDistance(b.state, K, 4);
  return b;
}

VqvaeConfig tinyConfig() {
  VqvaeConfig c;
  c.base_channels = 8;
  c.codebook_size = 16;
  c.code_dim = 4;
  c.learning_rate = 3e-3f;
  c.dead_code_threshold = 0.01f;
  return c;
}

}  // namespace

TEST_CASE("VQ-VAE: shapes, training lowers the loss, codebook alive, checkpoint round trip", "[model]") {
  applyRuntimeSettings();
  const VqvaeBatch batch = makeVqvaeBatch({syntheticBlock(2, true), syntheticBlock(3, false)});
  REQUIRE(batch.batch == 2);
  REQUIRE(batch.size == 8);
  REQUIRE(batch.state.size() == 2 * 512);
  REQUIRE(batch.sdf.size() == 2 * 512);

  VqvaeModel model(tinyConfig(), 8, 4, Device::kCpu, 7);
  REQUIRE(model.latentSize() == 2);
  REQUIRE(model.parameterCount() > 0);

  // Shapes: z_e is B x D x 2^3; the heads give one value per voxel; codes per latent cell.
  REQUIRE(model.encode(batch).size() == 2u * 4u * 8u);
  {
    const VqvaeReconstruction r = model.reconstruct(batch);
    REQUIRE(r.state.size() == batch.state.size());
    REQUIRE(r.sdf.size() == batch.sdf.size());
    REQUIRE(r.codes.size() == 2u * 8u);
    for (auto s : r.state) REQUIRE(s <= 2);
    for (auto c : r.codes) REQUIRE((c >= 0 && c < 16));
  }

  const VqvaeStats first = model.trainStep(batch);
  REQUIRE(std::isfinite(first.loss));
  VqvaeStats last = first;
  for (int i = 1; i < 30; ++i) last = model.trainStep(batch);
  REQUIRE(model.step() == 30);
  INFO("loss " << first.loss << " -> " << last.loss);
  CHECK(last.loss < 0.5 * first.loss);
  CHECK(last.accuracy > first.accuracy);
  const double ppl = model.codebookPerplexity();
  INFO("perplexity " << ppl);
  CHECK(std::isfinite(ppl));
  // The EMA counts start at one a code, so that perplexity is above 1 even for a
  // collapsed codebook: what shows it alive is the codes the trained model uses. The 16
  // latent cells of two different blocks take more than one code.
  std::map<int, int> used;
  for (const auto c : model.reconstruct(batch).codes) ++used[static_cast<int>(c)];
  INFO("codes used " << used.size());
  CHECK(used.size() >= 2);
  double entropy = 0;
  for (const auto& [code, n] : used) entropy -= n / 16.0 * std::log(n / 16.0);
  CHECK(std::exp(entropy) > 1.5);

  // Save -> load into a differently seeded model: identical outputs.
  ScratchDir scratch("vqvae_checkpoint");
  const auto file = scratch.path / "ckpt.pt";
  model.save(file, R"({"k":1})");
  REQUIRE(VqvaeModel::readCheckpointExtra(file) == R"({"k":1})");
  VqvaeModel other(tinyConfig(), 8, 4, Device::kCpu, 99);
  REQUIRE(other.load(file) == R"({"k":1})");
  REQUIRE(other.step() == 30);
  const VqvaeReconstruction a = model.reconstruct(batch), b = other.reconstruct(batch);
  CHECK(a.state == b.state);
  CHECK(a.sdf == b.sdf);
  CHECK(a.codes == b.codes);
  CHECK(model.encode(batch) == other.encode(batch));
  CHECK(model.codebookPerplexity() == other.codebookPerplexity());
  // Training continues identically from the restored optimiser state.
  CHECK(model.trainStep(batch).loss == other.trainStep(batch).loss);

  // A model of another shape refuses the checkpoint.
  VqvaeConfig wide = tinyConfig();
  wide.base_channels = 16;
  VqvaeModel wrong(wide, 8, 4, Device::kCpu, 1);
  CHECK_THROWS(wrong.load(file));
}

TEST_CASE("trainVqvae: checkpoints, resume continues, another model config is refused, evalVqvae", "[model][io]") {
  applyRuntimeSettings();
  namespace fs = std::filesystem;
  ScratchDir scratch("vqvae_train");
  const fs::path& root = scratch.path;
  const fs::path data = root / "blocks", run = root / "run";
  fs::create_directories(data);
  // A 6-block cache of K = 8 by hand: 4 train, 2 val.
  BlockShardWriter w(data / shardFileName(0), 0);
  Json blocks = Json::array();
  for (int i = 0; i < 6; ++i) {
    BlockRecord meta;
    meta.scene_id = "s" + std::to_string(i);
    meta.split = i < 4 ? "train" : "val";
    blocks.push_back(blockRecordToJson(w.add(syntheticBlock(2 + i % 2, i % 3 == 0), meta)));
  }
  w.commit();
  BlockSetConfig bc;
  bc.size = 8;
  bc.voxel_size = 0.075f;
  bc.sdf_truncation = 4;
  writeJsonFileAtomic(data / "index.json",
                      Json{{"format", "voxscene-blocks"},
                           {"version", 1},
                           {"config", blockSetConfigToJson(bc)},
                           {"shards", Json::array({Json{{"file", shardFileName(0)}, {"blocks", 6}, {"bytes", w.bytes()},
                                                        {"rooms", Json::array()}}})},
                           {"blocks", blocks}});

  VqvaeTrainOptions opt;
  opt.config.vqvae = tinyConfig();
  opt.config.vqvae.checkpoint_every = 2;
  opt.config.vqvae.log_every = 1;
  opt.data = data;
  opt.out = run;
  opt.steps = 3;
  opt.batch = 2;
  opt.seed = 5;
  opt.command_line = "voxscene train-vqvae (test)";
  const VqvaeTrainResult a = trainVqvae(opt);
  CHECK(a.first_step == 0);
  CHECK(a.last_step == 3);
  CHECK(a.train_blocks == 4);
  CHECK(fs::exists(run / "checkpoint.pt"));
  CHECK(fs::exists(run / "config.json"));
  CHECK(fs::exists(run / "log.jsonl"));

  opt.resume = true;
  opt.steps = 5;
  const VqvaeTrainResult b = trainVqvae(opt);
  CHECK(b.first_step == 3);
  CHECK(b.last_step == 5);

  // A stop request saves at once.
  std::atomic<bool> stop{true};
  opt.stop = &stop;
  opt.steps = 100;
  const VqvaeTrainResult c = trainVqvae(opt);
  CHECK(c.interrupted);
  CHECK(c.last_step == 5);
  opt.stop = nullptr;

  // Refused starts write nothing: not the command line, not the config.
  const std::string commands = readFileBytes(run / "commands.txt"), config = readFileBytes(run / "config.json");
  CHECK(std::count(commands.begin(), commands.end(), '\n') == 3);  // three starts above
  VqvaeTrainOptions other = opt;
  other.config.vqvae.code_dim = 8;
  CHECK_THROWS_WITH(trainVqvae(other), Catch::Contains("vqvae.code_dim"));
  other = opt;
  other.config.vqvae.sdf_head = false;
  CHECK_THROWS_AS(trainVqvae(other), ConfigError);
  // A fresh start over a checkpoint would overwrite it: refused, naming --resume.
  other = opt;
  other.resume = false;
  CHECK_THROWS_WITH(trainVqvae(other), Catch::Contains("--resume"));
  CHECK(readFileBytes(run / "commands.txt") == commands);
  CHECK(readFileBytes(run / "config.json") == config);
  // A run refused before it starts leaves no folder behind.
  other.out = root / "never";
  other.data = root / "no-blocks-here";
  CHECK_THROWS_AS(trainVqvae(other), Error);
  CHECK_FALSE(fs::exists(other.out));

  const VqvaeEvalResult e = evalVqvae(run, data, "val");
  CHECK(e.blocks == 2);
  CHECK((e.target_iou >= 0 && e.target_iou <= 1));
  CHECK((e.context_accuracy >= 0 && e.context_accuracy <= 1));
  CHECK(std::isfinite(e.sdf_l1));
  // The numbers are those of the trained checkpoint: its own reconstruction of the two
  // val blocks, loaded into a fresh model, gives the same IoU, accuracy and code usage.
  {
    const BlockDataset ds = BlockDataset::open(data);
    std::vector<LocalBlock> val;
    for (std::size_t i : ds.indicesOfSplit("val")) val.push_back(ds.read(i));
    const VqvaeBatch vb = makeVqvaeBatch(val);
    VqvaeModel trained(opt.config.vqvae, 8, 4, Device::kCpu, 123);
    trained.load(run / "checkpoint.pt");
    const VqvaeReconstruction r = trained.reconstruct(vb);
    double inter = 0, uni = 0, ok = 0;
    for (std::size_t v = 0; v < vb.state.size(); ++v) {
      inter += vb.state[v] == 2 && r.state[v] == 2;
      uni += vb.state[v] == 2 || r.state[v] == 2;
      ok += vb.state[v] == r.state[v];
    }
    std::map<int, double> use;
    for (auto c : r.codes) use[c] += 1;
    double h = 0;
    for (const auto& [c, u] : use) h -= u / r.codes.size() * std::log(u / r.codes.size());
    INFO("codes used " << use.size() << " of " << r.codes.size() << " cells");
    CHECK(e.target_iou == Approx(inter / uni));
    CHECK(e.state_accuracy == Approx(ok / vb.state.size()));
    CHECK(e.perplexity == Approx(std::exp(h)));
    // Two blocks whose target cubes differ, 16 latent cells: after these 5 steps they
    // use 6 codes (perplexity 4.9); a collapsed codebook (one code) gives 1.
    CHECK(e.perplexity > 2.0);
  }
  CHECK_THROWS_AS(evalVqvae(run, data, "nosuch"), ConfigError);
}
