// Runs the real `voxscene` binary for CLI smoke tests.
#pragma once

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include <sys/wait.h>

struct CliResult {
  int code = -1;        // exit status; -1 when the process did not exit normally
  std::string output;   // stdout and stderr together
};

// Runs a shell command line, stdout and stderr together.
inline CliResult runCommand(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline CliResult runVoxscene(const std::string& args) { return runCommand(std::string(VOXSCENE_BINARY) + " " + args); }
