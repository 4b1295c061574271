// A training run stopped by a signal keeps its work: SIGTERM (what Slurm sends at a time
// limit, before it kills) and SIGINT (Ctrl-C) both make train-vqvae save a checkpoint at
// the step it reached and exit 128 + the signal (so a script stops there), and --resume
// continues from there.
#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <thread>

#include "test_cli_run.h"
#include "test_scratch.h"
#include "tiny_blocks_fixture.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

TEST_CASE("training: SIGTERM and SIGINT save a checkpoint at the step reached, and --resume continues",
          "[train][cli]") {
  ScratchDir scratch("training_stop");
  const fs::path& root = scratch.path;
  ProjectConfig cfg = testing::tinyModelsConfig();
  cfg.vqvae.log_every = 1;
  cfg.vqvae.checkpoint_every = 1000000;  // only the stop saves
  REQUIRE(testing::makeTinyRunInputs(root, cfg).blocks.blocks == 2);
  for (const char* signal : {"TERM", "INT"}) {
    CAPTURE(signal);
    const fs::path run = root / (std::string("vq_") + signal);
    const std::string train = std::string(VOXSCENE_BINARY) + " --threads 1 train-vqvae --config " +
                              (root / "cfg.json").string() + " --data " + (root / "blocks").string() + " --out " +
                              run.string();
    // In the background: wait until a few steps are logged, then send the signal.
    const std::string script = "(" + train + " --steps 1000000 > " + (root / "out.txt").string() +
                               " 2>&1 & pid=$!; for i in $(seq 600); do [ \"$(wc -l < " + (run / "log.jsonl").string() +
                               " 2>/dev/null || echo 0)\" -ge 3 ] && break; sleep 0.1; done; kill -" + signal +
                               " $pid; wait $pid)";
    const CliResult r = runCommand("bash -c '" + script + "'");
    INFO(r.output);
    CHECK(r.code == (std::string(signal) == "TERM" ? 143 : 130));
    CliResult printed;
    printed.output = readFileBytes(root / "out.txt");
    CHECK(lastJsonLine(printed).at("interrupted").get<bool>());
    REQUIRE(fs::is_regular_file(run / "checkpoint.pt"));
    const CliResult resumed = runCommand(train + " --steps 1 --resume");
    INFO(resumed.output);
    // Resuming a run already past --steps 1 starts from its saved step, not from 0.
    REQUIRE(resumed.code == 0);
    CHECK(lastJsonLine(resumed).at("first_step").get<int>() >= 3);
  }
}
