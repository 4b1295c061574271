// Pieces the trainers (VQ-VAE, LDM) share: the sample stream and the check that a
// checkpoint belongs to the run that resumes it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "voxscene/config.h"
#include "voxscene/io/json_io.h"

namespace voxscene {

// Sample s of the stream is position s mod N of epoch s / N; each epoch is `idx`
// shuffled by a generator seeded with (seed, epoch), so a resumed run continues the
// very same stream.
std::vector<std::size_t> epochOrder(const std::vector<std::size_t>& idx, std::uint64_t seed, std::int64_t epoch);

// That stream read a batch at a time: batch(step, B) is samples step*B .. step*B + B - 1
// (the current epoch's order kept between calls). One trainer's, one thread.
class SampleStream {
 public:
  SampleStream(std::vector<std::size_t> idx, std::uint64_t seed);
  std::vector<std::size_t> batch(std::int64_t step, int batch_size);
  // Rank `rank`'s share of the group's batch: the group of `world` ranks of
  // `per_rank` samples reads batch(step, world * per_rank), rank r its samples
  // r * per_rank .. (r + 1) * per_rank - 1. One rank: batch(step, per_rank).
  std::vector<std::size_t> share(std::int64_t step, int per_rank, int rank, int world);

 private:
  std::vector<std::size_t> idx_, order_;
  std::uint64_t seed_;
  std::int64_t epoch_ = -1;
};

// `section` of the resolved config without the keys that only steer a run.
Json withoutKeys(Json section, std::initializer_list<const char*> run_only);

// Throws ConfigError naming the checkpoint and the first key of `now` (dotted for
// nested objects: "ldm.base_channels") whose value differs in `saved`, or that
// `saved` lacks. Keys only in `saved` are ignored (older checkpoints stored more).
void checkSameModelKey(const Json& saved, const Json& now, const std::filesystem::path& checkpoint);

// Opens RUN/log.jsonl for appending (IoError naming it where it cannot be).
void openTrainingLog(std::ofstream& log, const std::filesystem::path& out);
// Appends one line and flushes it; a failed write (a full disk) is an IoError naming the log.
void appendTrainingLog(std::ofstream& log, const Json& line, const std::filesystem::path& out);

// The log lines of resumeFromCheckpoint (kept out of this header).
void warnNoCheckpoint(const std::filesystem::path& checkpoint);
void logResumed(const std::filesystem::path& checkpoint, std::int64_t step);

// --resume: when `checkpoint` exists, checks that its model key is `key`
// (checkSameModelKey) and loads it into `model` (VqvaeModel, LdmModel); without it,
// a warning and a fresh start.
template <class Model>
void resumeFromCheckpoint(Model& model, const std::filesystem::path& checkpoint, const Json& key) {
  if (!std::filesystem::exists(checkpoint)) {
    warnNoCheckpoint(checkpoint);
    return;
  }
  const Json saved = parseJson(Model::readCheckpointExtra(checkpoint), checkpoint.string());
  checkSameModelKey(saved.at("model"), key, checkpoint);
  model.load(checkpoint);
  logResumed(checkpoint, model.step());
}

// Appends `command_line` to RUN/commands.txt: a run records how it was trained (every
// start and resume), and export-model copies it into the package.
void appendCommandLine(const std::filesystem::path& out, const std::string& command_line);

// Refuses (ConfigError) a fresh start where `checkpoint` exists: it would be overwritten.
void refuseFreshStartOver(const std::filesystem::path& checkpoint);

// Every trainer's start, once its model is built: --resume when `resume`
// (resumeFromCheckpoint; every rank of a group reads the checkpoint), else a refusal
// where a checkpoint would be overwritten; then, by the main rank only, the run folder
// with the resolved config and the command line. A refused start writes nothing. In
// `res` the step the run starts from, its train blocks and the model's parameter count.
template <class Model, class Result>
void startRun(Model& model, Result& res, bool resume, const std::filesystem::path& checkpoint, const Json& key,
              const ProjectConfig& config, const std::filesystem::path& out, std::size_t train_blocks,
              const std::string& command_line, bool main_rank = true) {
  if (resume) resumeFromCheckpoint(model, checkpoint, key);
  else refuseFreshStartOver(checkpoint);
  if (main_rank) {
    saveResolvedConfig(config, out);
    if (!command_line.empty()) appendCommandLine(out, command_line);
  }
  res.first_step = model.step();
  res.train_blocks = train_blocks;
  res.parameters = model.parameterCount();
}
}  // namespace voxscene
