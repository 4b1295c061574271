// voxscene: one binary, subcommands from one table, errors caught once here.
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>

#include <unistd.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "cli/stop_signal.h"
#include "voxscene/error.h"
#include "voxscene/util/limits.h"
#include "voxscene/util/runtime.h"

namespace {

// libgomp (the OpenMP of libtorch's pool and of Debian's OpenBLAS build) lets idle
// threads spin; with another job on the cores they spin against it, and batch-1
// sampling ran 5-7x slower on two shared cores. Passive waiting fixes that. libgomp
// reads OMP_WAIT_POLICY when it loads, before main, so set it and exec ourselves once;
// a user's own OMP_WAIT_POLICY is kept.
void preferPassiveOpenMp(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY")) return;
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  execv("/proc/self/exe", argv);  // returns only if it failed: run as we are
}

}  // namespace

int main(int argc, char** argv) {
  using namespace voxscene;
  preferPassiveOpenMp(argv);
  // Over a file-size limit (ulimit -f) a write fails with EFBIG, reported naming the
  // file, instead of the signal killing the process with half an output.
  std::signal(SIGXFSZ, SIG_IGN);
  // Diagnostics go to stderr; results go to stdout or files.
  spdlog::set_default_logger(spdlog::stderr_color_mt("voxscene"));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");

  CLI::App app{"voxscene: anchor-conditioned voxel diffusion for indoor scene arrangement"};
  app.require_subcommand(1);
  app.fallthrough();
  // --version also shows the libtorch settings in force (as `doctor` does).
  app.set_version_flag("--version", [] {
    applyRuntimeSettings(0);
    return std::string("voxscene ") + VOXSCENE_VERSION + "\n" + runtimeReport().toString();
  });

  cli::CommonOptions common;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool plain = !a.empty() && a.find_first_of(" \t'\"$\\") == std::string::npos;
    common.command_line += (i ? " " : "") + (plain ? a : "'" + a + "'");
  }
  app.add_option("--threads", common.threads, "Worker threads (default 0: one per available core; generate and demo sample each scene on one)")
      ->check(CLI::Range(0, 1024));
  app.add_option_function<std::string>(
      "--seed", [&common](const std::string& v) { common.seed = cli::parseSeed(v); },
      "Random seed (0 to 18446744073709551615)");
  app.add_option_function<std::string>(
      "--device", [&common](const std::string& name) { common.device = parseDevice(name, "--device"); }, "cpu or cuda");
  app.add_option("--config", common.config, "Config file (configs/*.json)");
  app.add_option("--log-level", common.log_level, "trace|debug|info|warn|error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_flag("--quiet,-q", common.quiet, "Only warnings and errors");
  ResourceLimits& limits = resourceLimits();
  app.add_option("--max-memory-gb", limits.max_memory_gb,
                 "Refuse any single grid, image or tensor larger than this (GB)")
      ->capture_default_str()
      ->check(cli::positive(1e6));
  app.add_option("--max-extent", limits.max_extent,
                 "Refuse rooms, objects and meshes larger (or objects farther from their room's centre) than this "
                 "(metres)")
      ->capture_default_str()
      ->check(cli::finiteIn(0.01, 1e5));
  app.add_option("--max-input-mb", limits.max_input_mb,
                 "Refuse an input file (anchors, JSON, pickle, archive) larger than this (MB)")
      ->capture_default_str()
      ->check(cli::positive(1e7));
  app.add_option("--max-objects", limits.max_objects, "Refuse a scene with more objects than this")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t(1), std::size_t(10'000'000)));

  std::vector<std::pair<CLI::App*, cli::Action>> actions;
  for (const auto& cmd : cli::commandTable()) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.summary);
    sub->group(cmd.group);
    actions.emplace_back(sub, cmd.setup(*sub, common));
  }

  try {
    app.parse(argc, argv);
    spdlog::set_level(common.quiet ? spdlog::level::warn : spdlog::level::from_str(common.log_level));
    applyRuntimeSettings(common.threads);
    // A given --config is checked in every command, also those that take their config
    // from a model package or a result folder: a typo must not pass unnoticed.
    if (!common.config.empty()) {
      (void)cli::resolveConfig(common);
      RetrieveOptions placement;  // and its placement section, wherever it is used
      cli::applyConfigPlacement(common, cli::PlacementFlags{}, placement);
    }
    for (auto& [sub, action] : actions)
      if (sub->parsed()) action();
  } catch (const cli::StoppedBySignal& stopped) {
    return stopped.code;  // the work is saved and the result printed
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message; a bad flag is a user error like any other: exit 1.
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // Paths, permissions, a full disk: the user's environment, not a bug.
    const std::string p1 = e.path1().string(), p2 = e.path2().string();
    spdlog::error("{}{}{}: {}", p1, p2.empty() ? "" : " -> ", p2, e.code().message());
    return 1;
  } catch (const std::bad_alloc&) {
    spdlog::error("out of memory (a smaller input, or a lower --max-memory-gb to be refused earlier)");
    return 1;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return 2;
  }
  return 0;
}
