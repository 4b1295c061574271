// Runs the real `voxscene` binary for CLI smoke tests.
#pragma once

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include <sys/wait.h>

#include "voxscene/io/json_io.h"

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

// The shipped example bedroom (data/examples/bedroom.json) as `n` scenes room-0 ..
// room-(n-1): an anchors file of several scenes for the batch tests.
inline voxscene::Json exampleBedroomCopies(int n) {
  voxscene::Json a = voxscene::readJsonFile(std::string(VOXSCENE_SOURCE_DIR) + "/data/examples/bedroom.json");
  const voxscene::Json scene = a["scenes"][0];
  a["scenes"] = voxscene::Json::array();
  for (int k = 0; k < n; ++k) {
    voxscene::Json s = scene;
    s["scene_id"] = "room-" + std::to_string(k);
    a["scenes"].push_back(s);
  }
  return a;
}

// The last line of a command's output that is a JSON object (what the commands print
// last); fails the test where there is none.
inline voxscene::Json lastJsonLine(const CliResult& r) {
  const std::string out = "\n" + r.output;
  const std::size_t at = out.rfind("\n{");
  INFO(r.output);
  REQUIRE(at != std::string::npos);
  return voxscene::parseJson(out.substr(at + 1, out.find('\n', at + 1) - at - 1), "output");
}
