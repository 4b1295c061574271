// `voxscene solve-boxes`: the non-learned rival: a planner's anchor boxes pushed apart
// and back inside the room (generate/box_solver.h), written as a native anchors file
// for `gt-result --anchors`.
#include <cmath>
#include <iostream>

#include "cli/command.h"
#include "voxscene/error.h"
#include "voxscene/generate/box_solver.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/upstream_anchors.h"

namespace voxscene::cli {

Action setupSolveBoxes(CLI::App& sub, const CommonOptions&) {
  struct Opt {
    std::filesystem::path anchors, out;
    std::string format = "native";
    std::vector<float> room_size;
    UpstreamOptions upstream;
    BoxSolverOptions solver;
  };
  auto o = std::make_shared<Opt>();
  sub.add_option("--anchors", o->anchors, "Anchors file (docs/formats.md §4; other formats with --anchor-format)")
      ->required();
  sub.add_option("--out", o->out, "Native anchors file: the same scenes with the boxes moved")->required();
  sub.add_option("--anchor-format", o->format,
                 "native | atiss (= diffuscene: boxes.npz or JSON) | physcene | layoutgpt | m3dlayout");
  sub.add_option("--room-type", o->upstream.room_type, "Room type of upstream files that name none");
  sub.add_option("--room-size", o->room_size, "W D: a W x D m rectangular floor centred at the origin, "
                                               "for upstream scenes without a floor")
      ->expected(2)
      ->check(positive(1e5));
  sub.add_option("--height", o->upstream.height, "Room height (m) for upstream scenes without one")
      ->check(positive(1e5));
  sub.add_option("--px-per-metre", o->upstream.px_per_metre, "LayoutGPT: pixels per metre")
      ->check(positive(1e7));
  sub.add_option("--iterations", o->solver.iterations,
                 "Passes at most (pairs pushed apart, then boxes pulled inside; default 50)")
      ->check(CLI::Range(1, 10000000));
  sub.add_option("--gap", o->solver.gap, "Metres left between separated boxes and inside the floor (default 0.001)")
      ->check(finiteIn(0, 1));
  return [o] {
    prepareOutputFile(o->out, "--out");
    if (o->solver.iterations < 1)
      throw ConfigError("--iterations: must be at least 1 (got " + std::to_string(o->solver.iterations) + ")");
    if (!(o->solver.gap >= 0) || !std::isfinite(o->solver.gap))
      throw ConfigError("--gap: must be finite and >= 0 (got " + std::to_string(o->solver.gap) + ")");
    if (o->room_size.size() == 2) {
      const float w = o->room_size[0] / 2, d = o->room_size[1] / 2;
      if (!(w > 0 && d > 0)) throw ConfigError("--room-size: both extents must be positive");
      o->upstream.floor = {{-w, -d}, {w, -d}, {w, d}, {-w, d}};
    }
    std::vector<AnchorScene> scenes = readUpstreamAnchors(o->anchors, parseAnchorFormat(o->format), o->upstream);
    const BoxSolverStats st = solveBoxes(scenes, o->solver);
    writeAnchors(o->out, scenes);
    std::cout << nlohmann::json{{"out", o->out.string()},
                                {"scenes", st.scenes},
                                {"objects", st.objects},
                                {"converged", st.converged},
                                {"passes", st.passes},
                                {"overlaps_before", st.overlaps_before},
                                {"overlaps_after", st.overlaps_after},
                                {"outside_before", st.outside_before},
                                {"outside_after", st.outside_after},
                                {"moved", st.moved},
                                {"mean_move", st.mean_move},
                                {"max_move", st.max_move}}
                     .dump()
              << "\n";
  };
}

}  // namespace voxscene::cli
