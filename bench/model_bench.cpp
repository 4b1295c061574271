// Throughput of the models on this machine, next to the measured Conv3d peak:
//   - peak: one 3^3 Conv3d forward at the three shapes of LIBS.md (best of N); every
//     "of peak" is against the best of them (32 ch at 64^3), the machine's peak;
//   - VQ-VAE: a training step and an encode + decode (reconstruct), samples/s and
//     achieved GFLOP/s (training counted as 3 x the forward FLOPs);
//   - LDM: a training step (model only, batch B) and DDIM sampling per object
//     (batch 1 and batch 8), with the U-Net FLOPs per step.
// Weights are random (throughput does not depend on them); shapes follow --config.
// --device cuda times everything on the GPU (a CUDA build of libtorch: scripts/gpu_check.sh).
// Prints a table and, with --json, one JSON object per line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <torch/cuda.h>
#include <torch/torch.h>

#include "voxscene/config.h"
#include "voxscene/model/ldm.h"
#include "voxscene/model/ldm_conditions.h"
#include "voxscene/model/vqvae.h"
#include "voxscene/util/device.h"
#include "voxscene/util/runtime.h"

using namespace voxscene;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

torch::Device g_device = torch::kCPU;

// Waits for the GPU's queued work (nothing on the CPU).
void sync() {
  if (g_device.is_cuda()) torch::cuda::synchronize();
}

// Best wall time of `reps` runs after one warm-up.
template <class F>
double best(int reps, F&& f) {
  f();
  sync();
  double b = 1e30;
  for (int i = 0; i < reps; ++i) {
    const double t0 = now();
    f();
    sync();
    b = std::min(b, now() - t0);
  }
  return b;
}

double convPeak(int channels, int res, int reps) {
  torch::NoGradGuard ng;
  auto conv = torch::nn::Conv3d(torch::nn::Conv3dOptions(channels, channels, 3).padding(1));
  conv->to(g_device);
  auto x = torch::randn({1, channels, res, res, res}).to(g_device);
  const double t = best(reps, [&] { conv->forward(x); });
  return 2.0 * 27 * channels * channels * std::pow(res, 3) / t / 1e9;
}

// K^3 blocks with a box-shaped target and a floor, for the VQ-VAE.
std::vector<LocalBlock> blocks(int K, int n) {
  std::vector<LocalBlock> out;
  std::mt19937 rng(1);
  for (int i = 0; i < n; ++i) {
    LocalBlock b;
    b.size = K;
    b.state.assign(static_cast<std::size_t>(K) * K * K, kBlockFree);
    const int lo = K / 4 + static_cast<int>(rng() % 4), hi = 3 * K / 4;
    for (int c = 0; c < K; ++c)
      for (int y = 0; y < K; ++y)
        for (int a = 0; a < K; ++a) {
          auto& s = b.state[b.offset(a, y, c)];
          if (y == 0) s = kBlockContext;
          else if (a >= lo && a < hi && y < hi && c >= lo && c < hi) s = kBlockTarget;
        }
    b.cls.assign(b.state.size(), -1);
    b.instance.assign(b.state.size(), 0);
    b.sdf_sq = targetSignedSquaredDistance(b.state, K, 4);
    out.push_back(std::move(b));
  }
  return out;
}

BlockConditions conditions(int K, float s, int num_classes, const glm::ivec3& E) {
  std::vector<std::int16_t> cls(static_cast<std::size_t>(K) * K * K, -1);
  std::vector<std::int32_t> inst(cls.size(), 0);
  for (int c = 0; c < K; ++c)
    for (int a = 0; a < K; ++a) inst[static_cast<std::size_t>(c) * K * K + a] = -1;  // floor
  ConditionInputs in;
  in.lattice.size = K;
  in.lattice.voxel_size = s;
  in.num_classes = num_classes;
  in.expand = E;
  in.cls = &cls;
  in.instance = &inst;
  in.target.box.size = glm::vec3(0.3f * K * s);
  in.target.cls = 0;
  Box p;
  p.position = glm::vec3(0.3f * K * s, 0, 0);
  p.size = glm::vec3(0.2f * K * s);
  in.pending.push_back(ClassBox{p, 1 % num_classes});
  return rasteriseConditions(in);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("voxscene model throughput vs the Conv3d peak");
  std::string config;
  int threads = 0, reps = 3, vq_batch = 8, ldm_batch = 16, ddim_steps = 50, classes = 21;
  bool json = false;
  std::string device_name = "cpu";
  app.add_option("--config", config, "configs/*.json (block size, vqvae, ldm sections)");
  app.add_option("--device", device_name, "cpu | cuda");
  app.add_option("--threads", threads, "Torch threads (0: all cores)");
  app.add_option("--reps", reps, "Timed repetitions (best is kept)");
  app.add_option("--classes", classes, "Object classes N_c (21: bedroom)");
  app.add_option("--ddim-steps", ddim_steps, "DDIM steps per sample");
  app.add_flag("--json", json, "Also print JSON lines");
  CLI11_PARSE(app, argc, argv);
  applyRuntimeSettings(threads);
  const Device device = parseDevice(device_name, "--device");
  if (device == Device::kCuda) {
    if (!torch::cuda::is_available()) {
      std::fprintf(stderr, "--device cuda: this libtorch sees no CUDA device\n");
      return 1;
    }
    g_device = torch::kCUDA;
  }
  const ProjectConfig cfg = config.empty() ? ProjectConfig{} : loadConfig(config);
  const int K = cfg.block.size;
  torch::manual_seed(0);

  std::vector<nlohmann::json> rows;
  auto row = [&](const std::string& what, double per_s, const std::string& unit, double gflops, double peak) {
    rows.push_back({{"what", what}, {"rate", per_s}, {"unit", unit}, {"gflop_s", gflops}, {"peak_gflop_s", peak},
                    {"share_of_peak", peak > 0 ? gflops / peak : 0}});
  };

  const double p64 = convPeak(32, 64, reps), p16 = convPeak(64, 16, reps), p8 = convPeak(128, 8, reps);
  row("Conv3d 32 ch at 64^3 (peak)", 0, "", p64, p64);
  row("Conv3d 64 ch at 16^3", 0, "", p16, p64);
  row("Conv3d 128 ch at 8^3", 0, "", p8, p64);

  VqvaeModel vq(cfg.vqvae, K, cfg.block.sdf_truncation, device, 0);
  const VqvaeBatch vb = makeVqvaeBatch(blocks(K, vq_batch));
  const double fwd = vq.encoderFlops() + vq.decoderFlops();
  const double t_train = best(reps, [&] { vq.trainStep(vb); });
  row("VQ-VAE train step (batch " + std::to_string(vq_batch) + ")", vq_batch / t_train, "samples/s",
      3 * fwd * vq_batch / t_train / 1e9, p64);
  const double t_rec = best(reps, [&] { vq.reconstruct(vb); });
  row("VQ-VAE encode + decode (batch " + std::to_string(vq_batch) + ")", vq_batch / t_rec, "samples/s",
      fwd * vq_batch / t_rec / 1e9, p64);

  const LdmShape shape{K, cfg.vqvae.code_dim, classes};
  LdmModel ldm(cfg.ldm, shape, device, 0);
  ldm.setLatentScale(1.f);
  const BlockConditions c = conditions(K, cfg.voxel.voxel_size, classes, cfg.block.shift_extent);
  std::vector<BlockConditions> cb(ldm_batch, c);
  std::vector<float> z0(static_cast<std::size_t>(ldm_batch) * shape.latentValues());
  for (auto& v : z0) v = static_cast<float>(torch::randn({1}).item<double>());
  const double uf = ldm.unetFlops(), cf = ldm.conditionFlops();
  const double t_ltrain = best(reps, [&] { ldm.trainStep(cb, z0); });
  row("LDM train step (batch " + std::to_string(ldm_batch) + ", model only)", ldm_batch / t_ltrain, "samples/s",
      3 * (uf + cf) * ldm_batch / t_ltrain / 1e9, p64);
  for (int b : {1, 8}) {
    std::vector<BlockConditions> cs(b, c);
    std::vector<std::uint64_t> seeds(b);
    for (int i = 0; i < b; ++i) seeds[i] = i;
    const double t = best(std::max(1, reps - 1), [&] { ldm.sample(cs, seeds, Sampler::kDdim, ddim_steps); });
    row("LDM DDIM " + std::to_string(ddim_steps) + " steps (batch " + std::to_string(b) + ")", t / b, "s/object",
        (ddim_steps * uf + cf) * b / t / 1e9, p64);
  }

  std::printf("%s: ", device_name.c_str());
  std::printf("K = %d, %d threads; VQ-VAE %lld parameters, %.2f GFLOP/block forward; LDM %lld parameters, "
              "%.3f GFLOP per U-Net step, %.3f GFLOP conditions\n",
              K, runtimeReport().torch_threads, static_cast<long long>(vq.parameterCount()), fwd / 1e9,
              static_cast<long long>(ldm.parameterCount()), uf / 1e9, cf / 1e9);
  std::printf("%-48s %12s %-10s %9s %8s\n", "what", "rate", "unit", "GFLOP/s", "of peak");
  for (const auto& r : rows)
    std::printf("%-48s %12.3f %-10s %9.1f %7.0f%%\n", r["what"].get<std::string>().c_str(), r["rate"].get<double>(),
                r["unit"].get<std::string>().c_str(), r["gflop_s"].get<double>(),
                100 * r["share_of_peak"].get<double>());
  if (json)
    for (const auto& r : rows) std::cout << r.dump() << "\n";
  return 0;
}
