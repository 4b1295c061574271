// `voxscene solve-boxes`: the non-learned rival: a planner's anchor boxes pushed apart
// and back inside the room (layout/box_solver.h), written as a native anchors file
// for `gt-result --anchors`.
#include <cmath>
#include <iostream>

#include "cli/anchor_input.h"
#include "cli/command.h"
#include "voxscene/error.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/upstream_anchors.h"
#include "voxscene/layout/box_solver.h"

namespace voxscene::cli {

Action setupSolveBoxes(CLI::App& sub, const CommonOptions&) {
  struct Opt {
    AnchorInputFlags input;
    std::filesystem::path out;
    BoxSolverOptions solver;
  };
  auto o = std::make_shared<Opt>();
  addAnchorInputFlags(sub, o->input);
  sub.add_option("--out", o->out, "Native anchors file: the same scenes with the boxes moved")->required();
  sub.add_option("--iterations", o->solver.iterations,
                 "Passes at most (pairs pushed apart, then boxes pulled inside; default 50)")
      ->check(CLI::Range(1, 10000000));
  sub.add_option("--gap", o->solver.gap, "Metres left between separated boxes and inside the floor (default 0.001)")
      ->check(finiteIn(0, 1));
  return [o] {
    guardOutput(o->out, OutputKind::kAnchors, {o->input.anchors, o->input.floors});
    std::vector<AnchorScene> scenes = readAnchorInput(o->input);
    const BoxSolverStats st = solveBoxes(scenes, o->solver);
    writeAnchors(o->out, scenes);
    Json j = toJson(st);
    std::size_t dropped = 0;  // no class: not in the anchors file (native anchors have no place for them)
    for (const auto& s : scenes) dropped += s.dropped.size();
    j["dropped"] = dropped;
    j["out"] = o->out.string();
    std::cout << j.dump() << "\n";
  };
}

}  // namespace voxscene::cli
