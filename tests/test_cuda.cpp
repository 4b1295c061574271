// The models on a CUDA device, against the same runs on the CPU. Hidden ([.cuda]): they
// need a CUDA build of libtorch and a GPU, and fail (not skip) without one when asked
// for: scripts/gpu_check.sh runs them.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include <torch/cuda.h>

#include "test_cli_run.h"
#include "test_two_ranks.h"
#include "test_scratch.h"
#include "tiny_blocks_fixture.h"
#include "voxscene/io/json_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

// The JSON line of a command that must succeed.
Json succeeded(const CliResult& r) {
  INFO(r.output);
  REQUIRE(r.code == 0);
  return lastJsonLine(r);
}

double relDiff(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

}  // namespace

TEST_CASE("cuda: training and evaluation on the GPU give the CPU's numbers", "[.cuda]") {
  REQUIRE(torch::cuda::is_available());
  ScratchDir scratch("cuda");
  const fs::path& root = scratch.path;
  const ProjectConfig cfg = testing::tinyModelsConfig();
  testing::makeTinyRunInputs(root, cfg);
  const std::string data = " --config " + (root / "cfg.json").string() + " --data " + (root / "blocks").string();
  Json vq[2], ldm[2];
  for (int k = 0; k < 2; ++k) {
    const std::string dev = k == 0 ? "cpu" : "cuda";
    const std::string d = " --device " + dev + " --threads 1 ";
    vq[k] = succeeded(runVoxscene(d + "train-vqvae" + data + " --steps 3 --batch 2 --out " + (root / ("vq_" + dev)).string()));
    ldm[k] = succeeded(runVoxscene(d + "train-ldm" + data + " --vqvae " + (root / "vq_cpu").string() +
                                  " --steps 3 --batch 2 --out " + (root / ("ldm_" + dev)).string()));
  }
  // The same draws (CPU generators) on both: the losses agree to the GPU's rounding.
  CHECK(relDiff(vq[1].at("loss").get<double>(), vq[0].at("loss").get<double>()) < 1e-2);
  CHECK(relDiff(ldm[1].at("loss").get<double>(), ldm[0].at("loss").get<double>()) < 1e-2);
  // cuDNN's convolutions sum in another order: close, not equal.
  const std::string eval = " eval-vqvae --data " + (root / "blocks").string() + " --split train --model ";
  const Json c = succeeded(runVoxscene("--threads 1" + eval + (root / "vq_cpu").string()));
  const Json g = succeeded(runVoxscene("--threads 1 --device cuda" + eval + (root / "vq_cuda").string()));
  CHECK(relDiff(g.at("sdf_l1").get<double>(), c.at("sdf_l1").get<double>()) < 1e-2);
  CHECK(relDiff(g.at("state_accuracy").get<double>(), c.at("state_accuracy").get<double>()) < 1e-2);
}

TEST_CASE("cuda: two ranks on the GPU train as one process", "[.cuda]") {
  REQUIRE(torch::cuda::is_available());
  ScratchDir scratch("cuda_parallel");
  const fs::path& root = scratch.path;
  const ProjectConfig cfg = testing::tinyModelsConfig();
  testing::makeTinyRunInputs(root, cfg);
  const std::string args = "--device cuda --config " + (root / "cfg.json").string() + " train-vqvae --data " +
                           (root / "blocks").string() + " --steps 3 --out ";
  const Json one = succeeded(runVoxscene("--threads 1 " + args + (root / "one").string() + " --batch 2"));
  const Json both = succeeded(twoRanks(args + (root / "two").string(), 1));
  CHECK(relDiff(both.at("loss").get<double>(), one.at("loss").get<double>()) < 1e-3);
}
