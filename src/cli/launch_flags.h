// The data-parallel flags that train-vqvae and train-ldm share (train/launch.h).
#pragma once

#include <CLI/CLI.hpp>

#include "voxscene/train/launch.h"

namespace voxscene::cli {

// --world-size, --rank, --master-addr, --master-port, --dist-timeout.
void addLaunchFlags(CLI::App& sub, LaunchRequest& request);
// The launch of this process (flags, then torchrun's or Slurm's environment). A rank
// other than 0 logs warnings and errors only: rank 0 speaks for the group.
DataParallelOptions startRank(const LaunchRequest& request);

}  // namespace voxscene::cli
