// The subcommand table: each subcommand is one file in src/cli/ that adds its own flags
// to a CLI11 sub-app and calls into the core library. Shared flags live here, once.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "voxscene/config.h"
#include "voxscene/io/json_io.h"  // every command prints JSON
#include "voxscene/retrieve/retriever.h"
#include "voxscene/util/device.h"

namespace voxscene::cli {

// Flags every subcommand accepts (declared on the top-level app, usable after the
// subcommand name too).
struct CommonOptions {
  int threads = 0;               // 0 = one per hardware thread
  unsigned long long seed = 0;
  Device device = Device::kCpu;
  std::string config;            // configs/*.json; empty = built-in defaults
  std::string log_level = "info";
  bool quiet = false;
  std::string command_line;      // argv joined (recorded by the trainers)
};

struct Command {
  const char* group;  // the heading `--help` lists it under: the stage of the pipeline
  const char* name;
  const char* summary;
  // Adds flags to `sub`; returns the action to run once parsing is complete (after
  // logging and the runtime settings are applied). `common` outlives the action.
  std::function<std::function<void()>(CLI::App& sub, const CommonOptions& common)> setup;
};

// The config of --config over the built-in defaults.
ProjectConfig resolveConfig(const CommonOptions& common);

// Checks for numeric flags. CLI11's Range lets NaN through (every comparison with it is
// false), so float flags use these: a finite number with lo <= v <= hi.
CLI::Validator finiteIn(double lo, double hi);
// A finite number > 0 (and at most `hi`).
CLI::Validator positive(double hi = 1e9);
// --seed: decimal digits only, 0 to 2^64 - 1 (CLI11 would wrap -1 and 2^64); throws
// CLI::ValidationError naming the flag.
unsigned long long parseSeed(const std::string& value);

// --sampler ddim|ddpm into `out` (left empty when the flag is not given).
void addSamplerOption(CLI::App& sub, std::optional<Sampler>& out, const std::string& help);
// The placement flags, each with the option it sets (RetrieveOptions::visit's name): a
// flag given wins over the --config file's "placement" section (applyConfigPlacement).
struct PlacementFlags {
  std::vector<std::pair<const CLI::Option*, std::string>> keys;
  void add(const CLI::Option* flag, std::string key) { keys.emplace_back(flag, std::move(key)); }
};
// The flags of how retrieved models are placed (fit, anchor starts, settle, last resort),
// one set for `retrieve` and `generate --retrieve`, into `opt` (which must outlive the
// parse); `when` opens each help text ("" or "With --retrieve: ").
void addPlacementOptions(CLI::App& sub, RetrieveOptions& opt, const std::string& when, PlacementFlags& flags);
// `opt` with the --config file's "placement" section applied, but for the options of the
// flags given. ConfigError naming the file and key for a bad section.
void applyConfigPlacement(const CommonOptions& common, const PlacementFlags& flags, RetrieveOptions& opt);

// Every subcommand, grouped by pipeline stage in pipeline order (as `--help` lists them).
const std::vector<Command>& commandTable();

// Subcommand setup functions (one per file).
using Action = std::function<void()>;
Action setupDoctor(CLI::App& sub, const CommonOptions& common);
Action setupAssets(CLI::App& sub, const CommonOptions& common);
Action setupVoxelize(CLI::App& sub, const CommonOptions& common);
Action setupVoxelizeMesh(CLI::App& sub, const CommonOptions& common);
Action setupEvaluate(CLI::App& sub, const CommonOptions& common);
Action setupSynth(CLI::App& sub, const CommonOptions& common);
Action setupRender(CLI::App& sub, const CommonOptions& common);
Action setupRetrieve(CLI::App& sub, const CommonOptions& common);
Action setupGtResult(CLI::App& sub, const CommonOptions& common);
Action setupBlocks(CLI::App& sub, const CommonOptions& common);
Action setupTrainVqvae(CLI::App& sub, const CommonOptions& common);
Action setupEvalVqvae(CLI::App& sub, const CommonOptions& common);
Action setupTrainLdm(CLI::App& sub, const CommonOptions& common);
Action setupEvalLdm(CLI::App& sub, const CommonOptions& common);
Action setupGenerate(CLI::App& sub, const CommonOptions& common);
Action setupExportModel(CLI::App& sub, const CommonOptions& common);
Action setupDemo(CLI::App& sub, const CommonOptions& common);
Action setupReport(CLI::App& sub, const CommonOptions& common);
Action setupSolveBoxes(CLI::App& sub, const CommonOptions& common);
Action setupSimulate(CLI::App& sub, const CommonOptions& common);

}  // namespace voxscene::cli
