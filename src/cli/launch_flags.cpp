#include "cli/launch_flags.h"

#include <spdlog/spdlog.h>

#include "cli/command.h"

namespace voxscene::cli {

void addLaunchFlags(CLI::App& sub, LaunchRequest& request) {
  const char* group = "Data parallel (default: torchrun's RANK/WORLD_SIZE/MASTER_ADDR/MASTER_PORT, else Slurm's)";
  sub.add_option("--world-size", request.world_size, "Processes training together (N ranks of --batch each)")
      ->check(CLI::Range(1, 1 << 20))
      ->group(group);
  sub.add_option("--rank", request.rank, "This process's rank, 0 .. N-1 (rank 0 writes the run folder)")
      ->check(CLI::Range(0, (1 << 20) - 1))
      ->group(group);
  sub.add_option("--master-addr", request.master_addr, "Host of rank 0 (default 127.0.0.1)")->group(group);
  sub.add_option("--master-port", request.master_port, "Port rank 0 listens on (default 29500)")
      ->check(CLI::Range(1, 65535))
      ->group(group);
  sub.add_option("--dist-timeout", request.timeout_s,
                 "Seconds to wait for the other ranks, to join and at each step (default 300)")
      ->check(finiteIn(1, 1e6))
      ->group(group);
}

DataParallelOptions startRank(const LaunchRequest& request) {
  const DataParallelOptions o = resolveLaunch(request);
  if (o.world_size > 1) {
    if (o.rank != 0 && spdlog::get_level() < spdlog::level::warn) spdlog::set_level(spdlog::level::warn);
    spdlog::info("data parallel: rank {} of {}, rank 0 at {}:{}", o.rank, o.world_size, o.master_addr, o.master_port);
  }
  return o;
}

}  // namespace voxscene::cli
