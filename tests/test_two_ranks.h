// Two local ranks of one `voxscene` training command (data parallel over localhost).
#pragma once

#include <string>

#include <unistd.h>

#include "test_cli_run.h"

// A port of this test process's own, so that parallel suites do not meet.
inline int freshPort() {
  static int next = 20000 + static_cast<int>(getpid() % 2000) * 10;
  return next++;
}

// `args` (global flags and one training command) as two ranks of `batch` each, each rank
// with its own extra flags; rank 0's result (rank 1 runs beside it, its output dropped).
inline CliResult twoRanks(const std::string& args, int batch, const std::string& rank0_extra = "",
                          const std::string& rank1_extra = "") {
  const std::string port = std::to_string(freshPort());
  const std::string common = std::string(VOXSCENE_BINARY) + " --threads 1 " + args + " --batch " +
                             std::to_string(batch) + " --world-size 2 --master-port " + port;
  return runCommand("(" + common + " --rank 1 " + rank1_extra + " >/dev/null 2>&1 &) ; " + common + " --rank 0 " +
                    rank0_extra);
}
