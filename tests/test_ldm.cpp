#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "test_scratch.h"
#include "voxscene/blocks/local_block.h"
#include "voxscene/error.h"
#include "voxscene/model/ldm.h"
#include "voxscene/model/ldm_conditions.h"
#include "voxscene/util/runtime.h"

using namespace voxscene;

namespace {

Box axisBox(glm::vec3 pos, glm::vec3 half, float angle = 0.f) {
  Box b;
  b.position = pos;
  b.size = half;
  b.angle = angle;
  return b;
}

// A K^3 block lattice at the origin, voxel size 0.1, with the given content arrays.
struct InlineBlock {
  int K;
  std::vector<std::int16_t> cls;
  std::vector<std::int32_t> instance;
  explicit InlineBlock(int k) : K(k), cls(k * k * k, -1), instance(k * k * k, 0) {}
  std::size_t at(int a, int b, int c) const { return (static_cast<std::size_t>(c) * K + b) * K + a; }
};

ConditionInputs inputsFor(const InlineBlock& blk, const Box& target, int target_cls, glm::ivec3 E = {0, 0, 0}) {
  ConditionInputs in;
  in.lattice.frame = axisBox({0, 0, 0}, {1, 1, 1});
  in.lattice.size = blk.K;
  in.lattice.voxel_size = 0.1f;
  in.num_classes = 4;
  in.expand = E;
  in.cls = &blk.cls;
  in.instance = &blk.instance;
  in.target = ClassBox{target, target_cls};
  return in;
}

LdmConfig tinyConfig() {
  LdmConfig c;
  c.base_channels = 8;
  c.levels = 1;
  c.cond_channels = 8;
  c.timesteps = 50;
  c.sample_steps = 5;
  c.learning_rate = 2e-3f;
  c.ema_decay = 0.f;
  return c;
}

// An 8^3 block's conditions: a target box in the middle, class `cls`.
BlockConditions tinyConditions(int cls) {
  InlineBlock blk(8);
  for (int a = 0; a < 8; ++a)
    for (int c = 0; c < 8; ++c) blk.instance[blk.at(a, 0, c)] = -1;  // floor
  ConditionInputs in = inputsFor(blk, axisBox({0, 0, 0}, {0.2f, 0.2f, 0.2f}), cls);
  return rasteriseConditions(in);
}

}  // namespace

TEST_CASE("LDM conditions: generated voxels by class, pending boxes multi-hot, target box and kernel", "[ldm]") {
  // K = 10, s = 0.1: voxel a has its centre at x = (a - 4.5) * 0.1.
  InlineBlock blk(10);
  // Structure: the floor layer b = 0. Object 1 (class 2) generated: a 2x2x2 cube.
  // Object 2 (class 1) not generated: its voxels must not show in c_gen.
  for (int a = 0; a < 10; ++a)
    for (int c = 0; c < 10; ++c) blk.instance[blk.at(a, 0, c)] = -1;
  for (int a = 0; a < 2; ++a)
    for (int b = 1; b < 3; ++b)
      for (int c = 0; c < 2; ++c) {
        blk.instance[blk.at(a, b, c)] = 2;
        blk.cls[blk.at(a, b, c)] = 2;
      }
  blk.instance[blk.at(9, 9, 9)] = 3;
  blk.cls[blk.at(9, 9, 9)] = 1;
  // Target: half extents 0.2 at the centre -> voxels 3..6 on every axis (4^3 = 64).
  ConditionInputs in = inputsFor(blk, axisBox({0, 0, 0}, {0.2f, 0.2f, 0.2f}), 3);
  in.generated = [](std::int32_t id) { return id == 2; };
  // Two pending boxes of classes 0 and 1 that overlap along x.
  in.pending.push_back(ClassBox{axisBox({0.1f, 0.f, 0.f}, {0.19f, 0.06f, 0.06f}), 0});
  in.pending.push_back(ClassBox{axisBox({0.2f, 0.f, 0.f}, {0.19f, 0.06f, 0.06f}), 1});
  const BlockConditions c = rasteriseConditions(in);
  REQUIRE(c.size == 10);
  REQUIRE(c.num_classes == 4);
  REQUIRE(c.target_class == 3);
  CHECK(c.genCount(4) == 100);  // structure channel: the floor
  CHECK(c.genCount(2) == 8);    // the generated cube
  CHECK(c.genCount(1) == 0);    // object 3 is not generated
  CHECK(c.targetBoxCount() == 64);
  // Kernel with E = 0 around a centre on a voxel corner: the 2^3 voxels around it.
  CHECK(c.kernelCount() == 8);
  // Pending: centre x 0.1, half 0.19 -> voxel centres within [-0.09, 0.29]: a = 4..7;
  // y and z half 0.06 around 0 -> the voxels at ±0.05: 2 x 2; class 0: 4 x 4 = 16.
  CHECK(c.pendingCount(0) == 16);
  CHECK(c.pendingCount(1) == 16);  // a = 5..8
  std::size_t both = 0;
  for (auto m : c.pending) both += (m == 3u);
  CHECK(both == 12);  // a = 5..7 carry both class bits (logical OR)

  // Expansion by 2E grows every box by E voxels per side.
  ConditionInputs e = in;
  e.expand = {1, 0, 1};
  const BlockConditions ce = rasteriseConditions(e);
  CHECK(ce.targetBoxCount() == 6u * 4u * 6u);
  CHECK(ce.kernelCount() == 4u * 2u * 4u);  // (2E + 2) per axis around a corner

  // Rotated box: a 90° yaw swaps the footprint's axes.
  ConditionInputs r = inputsFor(blk, axisBox({0, 0, 0}, {0.3f, 0.1f, 0.1f}, static_cast<float>(M_PI / 2)), 0);
  const BlockConditions cr = rasteriseConditions(r);
  std::size_t along_z = 0;
  for (int cc = 0; cc < 10; ++cc) along_z += (cr.target[blk.at(4, 4, cc)] & 1);
  CHECK(along_z == 6);

  // Bad input is refused.
  ConditionInputs bad = in;
  bad.num_classes = 65;
  CHECK_THROWS_AS(rasteriseConditions(bad), FormatError);
}

TEST_CASE("LDM anchor shift: the kernel at any shifted centre covers the original centre", "[ldm]") {
  InlineBlock blk(16);
  const glm::ivec3 E{2, 0, 2};
  const Box truth = axisBox({0.f, 0.f, 0.f}, {0.27f, 0.13f, 0.33f}, 0.f);
  BlockLattice L;
  L.frame = truth;
  L.size = 16;
  L.voxel_size = 0.1f;
  // The voxel that holds the original centre (on a corner: any of the 8 around it).
  const glm::vec3 c0 = L.voxelCoords(truth.position);
  for (int dx = -E.x; dx <= E.x; ++dx)
    for (int dz = -E.z; dz <= E.z; ++dz) {
      Box anchor = truth;
      anchor.position = truth.toWorld(glm::vec3(dx, 0, dz) * 0.1f);
      ConditionInputs in = inputsFor(blk, anchor, 1, E);
      in.lattice = L;
      const BlockConditions c = rasteriseConditions(in);
      const glm::ivec3 v0 = glm::ivec3(glm::floor(c0 + 0.5f));
      INFO("shift " << dx << ", " << dz);
      CHECK((c.target[blk.at(v0.x, v0.y, v0.z)] & 2) != 0);
      // The shifted box grown by 2E still holds every voxel of the original box.
      ConditionInputs orig = inputsFor(blk, truth, 1);
      orig.lattice = L;
      const BlockConditions co = rasteriseConditions(orig);
      for (std::size_t i = 0; i < co.target.size(); ++i)
        if (co.target[i] & 1) REQUIRE((c.target[i] & 1) != 0);
    }
}

TEST_CASE("LDM: shapes, one training step lowers the loss, deterministic sampling, checkpoint", "[ldm][model]") {
  applyRuntimeSettings();
  const LdmShape shape{8, 4, 4};
  LdmModel model(tinyConfig(), shape, Device::kCpu, 3);
  REQUIRE(model.parameterCount() > 0);
  REQUIRE(model.unetFlops() > 0);
  model.setLatentScale(0.5f);
  const std::vector<BlockConditions> conds{tinyConditions(1), tinyConditions(2)};
  // z0: class 1 -> +0.5 everywhere, class 2 -> -0.5 (learnable from y alone).
  std::vector<float> z0(2 * shape.latentValues());
  for (std::size_t i = 0; i < z0.size(); ++i) z0[i] = i < shape.latentValues() ? 0.5f : -0.5f;
  const double before = model.evaluate(conds, z0, 11).loss;
  for (int i = 0; i < 60; ++i) model.trainStep(conds, z0);
  const double after = model.evaluate(conds, z0, 11).loss;
  INFO("loss " << before << " -> " << after);
  CHECK(after < 0.7 * before);
  REQUIRE(model.step() == 60);

  // Deterministic per seed; another seed gives another sample.
  const auto a = model.sample(conds, {1, 2}, Sampler::kDdim, 5);
  const auto b = model.sample(conds, {1, 2}, Sampler::kDdim, 5);
  const auto c = model.sample(conds, {1, 3}, Sampler::kDdim, 5);
  REQUIRE(a.size() == 2 * shape.latentValues());
  CHECK(a == b);
  CHECK(a != c);
  CHECK(std::equal(a.begin(), a.begin() + shape.latentValues(), c.begin()));  // sample 0 kept its seed
  const auto d = model.sample(conds, {1, 2}, Sampler::kDdpm, 0);
  REQUIRE(d.size() == a.size());
  for (float v : d) REQUIRE(std::isfinite(v));
  CHECK_THROWS_AS(model.sample(conds, {1, 2}, Sampler::kDdim, 51), ConfigError);

  // Checkpoint round trip: the same samples after loading into a fresh model.
  ScratchDir scratch("ldm_checkpoint");
  const auto file = scratch.path / "ldm.pt";
  model.save(file, R"({"hello": 1})");
  LdmModel other(tinyConfig(), shape, Device::kCpu, 99);
  REQUIRE(other.load(file) == R"({"hello": 1})");
  CHECK(other.step() == 60);
  CHECK(other.latentScale() == 0.5f);
  CHECK(other.sample(conds, {1, 2}, Sampler::kDdim, 5) == a);
  LdmConfig wider = tinyConfig();
  wider.base_channels = 16;
  LdmModel wrong(wider, shape, Device::kCpu, 0);
  CHECK_THROWS_AS(wrong.load(file), FormatError);
}

TEST_CASE("LDM: latent shapes for K = 32 and K = 64", "[ldm][model]") {
  applyRuntimeSettings();
  LdmConfig cfg = tinyConfig();
  cfg.levels = 2;
  for (int K : {32, 64}) {
    const LdmShape shape{K, 4, 3};
    LdmModel m(cfg, shape, Device::kCpu, 0);
    m.setLatentScale(1.f);
    InlineBlock blk(K);
    ConditionInputs in = inputsFor(blk, axisBox({0, 0, 0}, {0.4f, 0.4f, 0.4f}), 0);
    in.num_classes = 3;
    const auto z = m.sample({rasteriseConditions(in)}, {5}, Sampler::kDdim, 2);
    CHECK(z.size() == static_cast<std::size_t>(4 * (K / 4) * (K / 4) * (K / 4)));
  }
  // A latent too small for the levels is refused with the key.
  LdmConfig deep = tinyConfig();
  deep.levels = 4;
  CHECK_THROWS_AS(LdmModel(deep, LdmShape{8, 4, 3}, Device::kCpu, 0), ConfigError);
}
