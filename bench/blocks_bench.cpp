// Per-block cost of the block cache at K = 32 (what `voxscene blocks` and the trainers'
// readers spend on each object): local block extraction (of which the target SDF),
// record encoding and decoding, on a synthetic room of a bed-sized box beside a
// nightstand on a floor (the block of tests/test_blocks.cpp "blocks at K = 32"). Each
// step runs --reps times after one warm-up; the median of --rounds rounds is printed
// as one table row per step, and with --json one JSON object per line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "test_block_fixture.h"
#include "voxscene/blocks/block_shard.h"
#include "voxscene/blocks/local_block.h"
#include "voxscene/util/runtime.h"
#include "voxscene/voxel/instance_grid.h"

using namespace voxscene;

namespace {

using block_fixture::kS;

using block_fixture::boxOf;
using block_fixture::fill;

using Clock = std::chrono::steady_clock;

// Median over `rounds` of the mean microseconds of `reps` calls of f, after one warm-up.
template <class F>
double medianUs(int rounds, int reps, F&& f) {
  f();
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < reps; ++i) f();
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / reps);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("voxscene block cache: per-block extraction, SDF, encode and decode time at K = 32");
  int size = 32, reps = 200, rounds = 5;
  bool json = false;
  app.add_option("--size", size, "Block size K")->check(CLI::Range(2, 256));
  app.add_option("--reps", reps, "Calls per timed round")->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "Timed rounds (the median is kept)")->check(CLI::PositiveNumber);
  app.add_flag("--json", json, "Also print JSON lines");
  CLI11_PARSE(app, argc, argv);
  applyRuntimeSettings(1);  // malloc tuning: page faults are slow on these VMs

  Lattice lat;
  lat.voxel_size = kS;
  InstanceGrid g(lat, glm::ivec3(0), glm::ivec3(40));
  g.class_names = {"double_bed", "nightstand", "structure"};
  fill(g, {0, 0, 0}, {40, 1, 40}, -1, 2);
  fill(g, {8, 1, 8}, {30, 9, 32}, 1, 0);
  fill(g, {31, 1, 10}, {36, 6, 15}, 2, 1);
  const Box box = boxOf({8, 1, 8}, {30, 9, 32});
  LocalBlockOptions opt;
  opt.size = size;

  LocalBlock b = extractLocalBlock(g, box, 0, opt);
  const double extract = medianUs(rounds, reps, [&] { b = extractLocalBlock(g, box, 0, opt); });
  const double sdf = medianUs(rounds, reps, [&] { b.sdf_sq = targetSignedSquaredDistance(b.state, size, 4); });
  std::string rec = encodeBlock(b);
  const double enc = medianUs(rounds, reps, [&] { rec = encodeBlock(b); });
  LocalBlock d;
  const double dec = medianUs(rounds, reps, [&] { d = decodeBlock(rec.data(), rec.size(), "bench"); });
  if (d.state != b.state || d.sdf_sq != b.sdf_sq) {
    std::fprintf(stderr, "blocks_bench: the decoded block differs from the encoded one\n");
    return 1;
  }

  struct Row {
    const char* what;
    double us;
  };
  const Row rows[] = {{"extract (SDF included)", extract}, {"target SDF", sdf}, {"encode", enc}, {"decode", dec}};
  std::printf("K = %d, 1 thread, median of %d rounds of %d calls; record %zu bytes (%d^3 voxels)\n", size, rounds,
              reps, rec.size(), size);
  std::printf("%-28s %12s\n", "step", "us/block");
  for (const auto& r : rows) std::printf("%-28s %12.1f\n", r.what, r.us);
  if (json)
    for (const auto& r : rows)
      std::cout << nlohmann::json{{"what", r.what}, {"us_per_block", r.us}, {"size", size}, {"record_bytes", rec.size()}}
                       .dump()
                << "\n";
  return 0;
}
