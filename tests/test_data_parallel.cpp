// Data-parallel training: two local ranks of batch B against one process of
// batch 2B (the real binary, torch.distributed over Gloo on localhost), resume, and a
// rank that is missing or dies; and the launch conventions (torchrun, Slurm, flags).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "test_cli_run.h"
#include "test_two_ranks.h"
#include "test_scratch.h"
#include "tiny_blocks_fixture.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/train/launch.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

// The per-step losses of RUN/log.jsonl, the last line of each step.
std::map<int, double> stepLosses(const fs::path& run) {
  std::map<int, double> out;
  std::ifstream in(run / "log.jsonl");
  for (std::string line; std::getline(in, line);) {
    const Json j = parseJson(line, "log.jsonl");
    out[j.at("step").get<int>()] = j.at("loss").get<double>();
  }
  return out;
}

void checkClose(double a, double b, double rel, const std::string& what) {
  INFO(what << ": " << a << " vs " << b);
  CHECK(std::abs(a - b) <= rel * std::max(1.0, std::abs(b)));
}

}  // namespace

TEST_CASE("data parallel: two ranks of batch 1 train as one process of batch 2, and resume", "[train][parallel]") {
  ScratchDir scratch("data_parallel");
  const fs::path& root = scratch.path;
  ProjectConfig cfg = testing::tinyModelsConfig();
  cfg.vqvae.log_every = 1;
  // Two blocks: each step's batch of two is one epoch, so the ranks see different blocks.
  REQUIRE(testing::makeTinyRunInputs(root, cfg).blocks.blocks == 2);
  const std::string data = " --config " + (root / "cfg.json").string() + " --data " + (root / "blocks").string();

  // VQ-VAE: the same losses, and the same weights (eval-vqvae's reconstructions).
  const CliResult one = runVoxscene("--threads 1 train-vqvae" + data + " --out " + (root / "vq1").string() +
                                    " --steps 3 --batch 2");
  REQUIRE(one.code == 0);
  const CliResult two = twoRanks("train-vqvae" + data + " --out " + (root / "vq2").string() + " --steps 3", 1);
  INFO(two.output);
  REQUIRE(two.code == 0);
  checkClose(lastJsonLine(two).at("loss").get<double>(), lastJsonLine(one).at("loss").get<double>(), 1e-5, "vq loss");
  CHECK(lastJsonLine(two).at("samples_per_s").get<double>() > 0);
  const auto vq1 = stepLosses(root / "vq1"), vq2 = stepLosses(root / "vq2");
  REQUIRE(vq1.size() == 3);
  REQUIRE(vq2.size() == 3);
  for (const auto& [step, loss] : vq1) checkClose(vq2.at(step), loss, 1e-5, "vq step " + std::to_string(step));
  const std::string eval = " eval-vqvae --data " + (root / "blocks").string() + " --split train --model ";
  const Json e1 = lastJsonLine(runVoxscene("--threads 1" + eval + (root / "vq1").string()));
  const Json e2 = lastJsonLine(runVoxscene("--threads 1" + eval + (root / "vq2").string()));
  checkClose(e2.at("sdf_l1").get<double>(), e1.at("sdf_l1").get<double>(), 1e-4, "vq sdf_l1");
  checkClose(e2.at("state_accuracy").get<double>(), e1.at("state_accuracy").get<double>(), 1e-4, "vq accuracy");
  // Only rank 0 wrote the run folder's files: one log record a step and one command
  // line, where two writers would have left two of each.
  CHECK(fs::exists(root / "vq2" / "checkpoint.pt"));
  auto lines = [](const fs::path& f) {
    std::ifstream in(f);
    int n = 0;
    for (std::string line; std::getline(in, line);) n += !line.empty();
    return n;
  };
  CHECK(lines(root / "vq2" / "log.jsonl") == 3);
  CHECK(lines(root / "vq2" / "commands.txt") == 1);

  // LDM: 5 steps in one process; 3 steps as two ranks, then both resume to 5. The loss of
  // step s is a function of the weights after step s - 1: equal losses at every step,
  // the two after the resume included, are equal weights.
  const std::string ldm = "train-ldm" + data + " --vqvae " + (root / "vq1").string() + " --out ";
  REQUIRE(runVoxscene("--threads 1 " + ldm + (root / "ldm1").string() + " --steps 5 --batch 2").code == 0);
  REQUIRE(twoRanks(ldm + (root / "ldm2").string() + " --steps 3", 1).code == 0);
  const CliResult resumed = twoRanks(ldm + (root / "ldm2").string() + " --steps 5 --resume", 1);
  INFO(resumed.output);
  REQUIRE(resumed.code == 0);
  CHECK(lastJsonLine(resumed).at("first_step") == 3);
  const auto l1 = stepLosses(root / "ldm1"), l2 = stepLosses(root / "ldm2");
  REQUIRE(l1.size() == 5);
  REQUIRE(l2.size() == 5);
  for (const auto& [step, loss] : l1) checkClose(l2.at(step), loss, 1e-5, "ldm step " + std::to_string(step));
}

TEST_CASE("data parallel: a missing or dying rank stops the others with a message, not a hang", "[train][parallel]") {
  ScratchDir scratch("data_parallel_loss");
  const fs::path& root = scratch.path;
  const ProjectConfig cfg = testing::tinyModelsConfig();
  testing::makeTinyRunInputs(root, cfg);
  const std::string train = "--threads 1 --config " + (root / "cfg.json").string() + " train-vqvae --data " +
                            (root / "blocks").string() + " --batch 2 --out ";
  // Rank 1 never comes.
  const CliResult alone = runVoxscene(train + (root / "a").string() + " --steps 2 --world-size 2 --rank 0" +
                                      " --dist-timeout 2 --master-port " + std::to_string(freshPort()));
  CHECK(alone.code == 1);
  CHECK_THAT(alone.output, Catch::Contains("rank 0 of 2") && Catch::Contains("did not form within 2 s"));
  CHECK_THAT(alone.output, !Catch::Contains("frame #"));  // no C++ backtrace
  // Rank 1 leaves after its first step.
  const CliResult left = twoRanks("--config " + (root / "cfg.json").string() + " train-vqvae --data " +
                                      (root / "blocks").string() + " --out " + (root / "b").string() +
                                      " --dist-timeout 20",
                                  2, "--steps 4", "--steps 1");
  CHECK(left.code == 1);
  CHECK_THAT(left.output, Catch::Contains("rank 0 of 2 lost the other ranks during") && Catch::Contains("--resume"));
  // A rank outside the world.
  const CliResult outside = runVoxscene(train + (root / "c").string() + " --world-size 2 --rank 2");
  CHECK(outside.code != 0);
}

TEST_CASE("launch: flags over torchrun's environment over Slurm's", "[train][parallel]") {
  std::map<std::string, std::string> env;
  const EnvLookup lookup = [&](const std::string& k) -> std::optional<std::string> {
    const auto it = env.find(k);
    if (it == env.end()) return std::nullopt;
    return it->second;
  };
  DataParallelOptions o = resolveLaunch({}, lookup);
  CHECK(o.world_size == 1);
  CHECK(o.rank == 0);

  env = {{"SLURM_NTASKS", "8"}, {"SLURM_PROCID", "5"}, {"SLURM_JOB_NODELIST", "gpu[07-10,12],cpu3"}};
  o = resolveLaunch({}, lookup);
  CHECK(o.world_size == 8);
  CHECK(o.rank == 5);
  CHECK(o.master_addr == "gpu07");
  CHECK(o.master_port == 29500);
  env["MASTER_PORT"] = "31000";
  CHECK(resolveLaunch({}, lookup).master_port == 31000);

  env = {{"WORLD_SIZE", "4"}, {"RANK", "3"}, {"MASTER_ADDR", "node1"}, {"MASTER_PORT", "29400"},
         {"SLURM_NTASKS", "8"}, {"SLURM_PROCID", "5"}};
  o = resolveLaunch({}, lookup);
  CHECK(o.world_size == 4);
  CHECK(o.rank == 3);
  CHECK(o.master_addr == "node1");
  CHECK(o.master_port == 29400);

  LaunchRequest flags;
  flags.rank = 1;
  flags.master_addr = "10.0.0.2";
  flags.master_port = 29999;
  o = resolveLaunch(flags, lookup);
  CHECK(o.rank == 1);
  CHECK(o.world_size == 4);
  CHECK(o.master_addr == "10.0.0.2");
  CHECK(o.master_port == 29999);

  env["RANK"] = "four";
  CHECK_THROWS_WITH(resolveLaunch({}, lookup), Catch::Contains("RANK = 'four'"));
  env["RANK"] = "4";
  CHECK_THROWS_WITH(resolveLaunch({}, lookup), Catch::Contains("outside a world of 4") && Catch::Contains("WORLD_SIZE"));

  CHECK(firstSlurmHost("node01") == "node01");
  CHECK(firstSlurmHost("node01,node02") == "node01");
  CHECK(firstSlurmHost("n[003-005]") == "n003");
  CHECK(firstSlurmHost("rack[2,4]-gpu") == "rack2-gpu");
}

TEST_CASE("the Slurm training template as local ranks: scripts/run_train_local.sh", "[train][parallel]") {
  ScratchDir scratch("data_parallel_slurm");
  const fs::path& root = scratch.path;
  const ProjectConfig cfg = testing::tinyModelsConfig();
  testing::makeTinyRunInputs(root, cfg);
  const std::string vars = "N=2 STAGE=vqvae STEPS=2 BATCH=1 MASTER_PORT=" + std::to_string(freshPort()) +
                           " VOXSCENE=" + VOXSCENE_BINARY + " CONFIG=" + (root / "cfg.json").string() +
                           " DATA=" + (root / "blocks").string() + " RUN=" + (root / "run").string();
  const CliResult r = runCommand(vars + " bash " + VOXSCENE_SOURCE_DIR + "/scripts/run_train_local.sh");
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK(lastJsonLine(r).at("last_step") == 2);
  CHECK(fs::exists(root / "run" / "checkpoint.pt"));
  CHECK_THAT(readFileBytes(root / "run" / ".rank_0.log"), Catch::Contains("rank 0 of 2"));
}
