#include "voxscene/train/launch.h"

#include <cstdlib>

#include "voxscene/error.h"

namespace voxscene {

namespace {

int parseInt(const std::string& text, const std::string& name, int lo, int hi) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || v < lo || v > hi)
    throw ConfigError(name + " = '" + text + "' is not an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<int>(v);
}

}  // namespace

std::string firstSlurmHost(const std::string& nodelist) {
  // The first entry: up to the first comma outside brackets.
  std::string first;
  int depth = 0;
  for (char c : nodelist) {
    if (c == ',' && depth == 0) break;
    depth += (c == '[') - (c == ']');
    first += c;
  }
  const std::size_t open = first.find('[');
  if (open == std::string::npos) return first;
  // prefix[range,...]suffix: the range's first number, zero padding kept.
  const std::size_t close = first.find(']', open);
  const std::string inside = first.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
  const std::string start = inside.substr(0, inside.find_first_of(",-"));
  return first.substr(0, open) + start + (close == std::string::npos ? "" : first.substr(close + 1));
}

DataParallelOptions resolveLaunch(const LaunchRequest& flags, const EnvLookup& env) {
  DataParallelOptions o;
  o.timeout_s = flags.timeout_s;
  const bool torchrun = env("WORLD_SIZE").has_value();
  const bool slurm = !torchrun && env("SLURM_NTASKS").has_value() && env("SLURM_PROCID").has_value();
  auto fromEnv = [&](const char* name, int lo, int hi, int fallback) {
    const auto v = env(name);
    return v ? parseInt(*v, name, lo, hi) : fallback;
  };
  if (torchrun) {
    o.world_size = fromEnv("WORLD_SIZE", 1, 1 << 20, 1);
    o.rank = fromEnv("RANK", 0, (1 << 20) - 1, 0);
    if (const auto a = env("MASTER_ADDR")) o.master_addr = *a;
  } else if (slurm) {
    o.world_size = fromEnv("SLURM_NTASKS", 1, 1 << 20, 1);
    o.rank = fromEnv("SLURM_PROCID", 0, (1 << 20) - 1, 0);
    if (const auto a = env("MASTER_ADDR"))
      o.master_addr = *a;
    else if (const auto nodes = env("SLURM_JOB_NODELIST"))
      o.master_addr = firstSlurmHost(*nodes);
  }
  o.master_port = fromEnv("MASTER_PORT", 1, 65535, o.master_port);
  // The flags' ranges are checked where the group forms (DataParallel's constructor).
  if (flags.world_size >= 0) o.world_size = flags.world_size;
  if (flags.rank >= 0) o.rank = flags.rank;
  if (!flags.master_addr.empty()) o.master_addr = flags.master_addr;
  if (flags.master_port >= 0) o.master_port = flags.master_port;
  if (o.rank >= o.world_size)
    throw ConfigError("rank " + std::to_string(o.rank) + " is outside a world of " + std::to_string(o.world_size) +
                      (torchrun ? " (RANK, WORLD_SIZE)" : slurm ? " (SLURM_PROCID, SLURM_NTASKS)" : ""));
  return o;
}

DataParallelOptions resolveLaunch(const LaunchRequest& flags) {
  return resolveLaunch(flags, [](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (!v) return std::nullopt;
    return std::string(v);
  });
}

}  // namespace voxscene
