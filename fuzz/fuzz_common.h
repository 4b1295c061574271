// What every reader fuzz target shares: a per-process scratch folder for readers that
// take a path, and the rule that a reader may only fail with a voxscene::Error.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"

namespace voxscene::fuzz {

// A fresh folder under $TMPDIR for this process (libFuzzer -jobs / -fork run several
// processes at once; a shared path would mix their inputs), removed at normal exit.
// libFuzzer often ends with _Exit, which skips that: scripts/fuzz.sh points TMPDIR at a
// folder of build-fuzz/ that it clears.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "voxscene_fuzz_XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) {
      std::perror("voxscene fuzz: mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratchDir(), ec);
    });
    return std::filesystem::path(tmpl);
  }();
  return dir;
}

// Writes `size` bytes to `name` inside scratchDir() (sub-folders created) and returns the path.
inline std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path p = scratchDir() / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "voxscene fuzz: cannot write %s\n", p.c_str());
    std::abort();
  }
  return p;
}

// Runs one read. A voxscene::Error is the reader refusing the input, as it should; any
// other exception (a nlohmann type_error, std::bad_alloc, std::out_of_range, ...) would
// reach main as "internal error", so it is a finding: report it and abort, which
// libFuzzer records as a crash with the input that caused it.
template <typename Read>
void expectOnlyVoxsceneErrors(const char* what, Read&& read) {
  try {
    read();
  } catch (const Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxscene fuzz: %s threw a non-voxscene exception: %s\n", what, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "voxscene fuzz: %s threw a non-std exception\n", what);
    std::abort();
  }
}

// Readers warn through spdlog; at thousands of inputs a second that is only noise.
inline void quietLogs() { spdlog::set_level(spdlog::level::off); }

}  // namespace voxscene::fuzz
