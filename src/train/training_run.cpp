#include "voxscene/train/training_run.h"

#include <cerrno>
#include <cstring>
#include <utility>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/util/random.h"

namespace voxscene {

std::vector<std::size_t> epochOrder(const std::vector<std::size_t>& idx, std::uint64_t seed, std::int64_t epoch) {
  std::vector<std::size_t> o = idx;
  Rng rng(seed * 1000003ull + static_cast<std::uint64_t>(epoch));
  libstdcxx::shuffle(o.begin(), o.end(), rng);
  return o;
}

SampleStream::SampleStream(std::vector<std::size_t> idx, std::uint64_t seed) : idx_(std::move(idx)), seed_(seed) {
  VOX_CHECK(!idx_.empty());
}

std::vector<std::size_t> SampleStream::batch(std::int64_t step, int batch_size) {
  std::vector<std::size_t> out;
  out.reserve(static_cast<std::size_t>(batch_size));
  const std::size_t N = idx_.size();
  for (int j = 0; j < batch_size; ++j) {
    const std::uint64_t s = static_cast<std::uint64_t>(step) * static_cast<std::uint64_t>(batch_size) + j;
    const std::int64_t epoch = static_cast<std::int64_t>(s / N);
    if (epoch != epoch_) {
      order_ = epochOrder(idx_, seed_, epoch);
      epoch_ = epoch;
    }
    out.push_back(order_[s % N]);
  }
  return out;
}

std::vector<std::size_t> SampleStream::share(std::int64_t step, int per_rank, int rank, int world) {
  VOX_CHECK(world >= 1 && rank >= 0 && rank < world);
  if (world == 1) return batch(step, per_rank);
  const std::vector<std::size_t> all = batch(step, per_rank * world);
  return std::vector<std::size_t>(all.begin() + rank * per_rank, all.begin() + (rank + 1) * per_rank);
}

Json withoutKeys(Json section, std::initializer_list<const char*> run_only) {
  for (const char* k : run_only) section.erase(k);
  return section;
}

namespace {

void compare(const Json& saved, const Json& now, const std::string& prefix, const std::filesystem::path& file) {
  for (auto it = now.begin(); it != now.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    const bool has = saved.is_object() && saved.contains(it.key());
    if (has && it.value().is_object() && saved[it.key()].is_object()) {
      compare(saved[it.key()], it.value(), key, file);
      continue;
    }
    if (!has || saved[it.key()] != it.value())
      throw ConfigError(file.string() + ": checkpoint of another model: '" + key + "' was " +
                        (has ? saved[it.key()].dump() : std::string("missing")) + ", now " + it.value().dump());
  }
}

}  // namespace

void openTrainingLog(std::ofstream& log, const std::filesystem::path& out) {
  log.open(out / "log.jsonl", std::ios::app);
  if (!log) throw IoError((out / "log.jsonl").string() + ": cannot open for appending");
}

namespace {

// One line onto `f` (the stream of `file`), flushed; a failed write is an IoError naming it.
void appendLine(std::ofstream& f, const std::string& line, const std::filesystem::path& file) {
  errno = 0;
  f << line << "\n" << std::flush;
  if (!f) throw IoError("cannot write " + file.string() + ": " + std::strerror(errno ? errno : EIO));
}

}  // namespace

void appendTrainingLog(std::ofstream& log, const Json& line, const std::filesystem::path& out) {
  appendLine(log, line.dump(), out / "log.jsonl");
}

void appendCommandLine(const std::filesystem::path& out, const std::string& command_line) {
  std::ofstream f(out / "commands.txt", std::ios::app);
  appendLine(f, command_line, out / "commands.txt");
}

void refuseFreshStartOver(const std::filesystem::path& checkpoint) {
  std::error_code ec;
  if (std::filesystem::exists(checkpoint, ec))
    throw ConfigError(checkpoint.parent_path().string() + " holds a training run (" + checkpoint.filename().string() +
                      "): --resume continues it; another --out starts afresh");
}

void warnNoCheckpoint(const std::filesystem::path& checkpoint) {
  spdlog::warn("resume: {} does not exist, starting from scratch", checkpoint.string());
}

void logResumed(const std::filesystem::path& checkpoint, std::int64_t step) {
  spdlog::info("resumed {} at step {}", checkpoint.string(), step);
}

void checkSameModelKey(const Json& saved, const Json& now, const std::filesystem::path& checkpoint) {
  compare(saved, now, "", checkpoint);
}

}  // namespace voxscene
