// Where a training process stands in a data-parallel job: its rank, the world size and
// rank 0's address, from the launch conventions users already have. Each field is
// taken from, in order:
//   1. the command's flags (--world-size, --rank, --master-addr, --master-port);
//   2. torchrun's environment: WORLD_SIZE, RANK, MASTER_ADDR, MASTER_PORT;
//   3. Slurm's (srun): SLURM_NTASKS, SLURM_PROCID, the first host of
//      SLURM_JOB_NODELIST (MASTER_PORT, else 29500);
//   4. one process.
// LOCAL_RANK (torchrun) and SLURM_LOCALID are not read: one device a node.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "voxscene/model/data_parallel.h"

namespace voxscene {

// What the flags asked for; unset fields (-1, empty) fall to the environment.
struct LaunchRequest {
  int world_size = -1;
  int rank = -1;
  std::string master_addr;
  int master_port = -1;
  double timeout_s = 300;
};

// A variable of the environment, or nothing.
using EnvLookup = std::function<std::optional<std::string>(const std::string&)>;

// The launch `flags` and `env` describe. Throws ConfigError naming the variable or flag
// whose value is no integer in range, and where a rank is outside the world.
DataParallelOptions resolveLaunch(const LaunchRequest& flags, const EnvLookup& env);
// With the process's environment.
DataParallelOptions resolveLaunch(const LaunchRequest& flags);

// The first host of a Slurm node list: "node[03-05,9],gpu1" -> "node03".
std::string firstSlurmHost(const std::string& nodelist);

}  // namespace voxscene
