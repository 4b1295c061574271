// `voxscene demo --out DIR`: the README's first command after the build.
#include <cstdio>
#include <iostream>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "voxscene/demo/demo.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/report/html_report.h"
#include "voxscene/util/runtime.h"

namespace voxscene::cli {

Action setupDemo(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<DemoOptions>();
  sub.add_option("--out", opt->out, "Output folder (one folder an example, one a scene)")->required();
  sub.add_option("--examples", opt->examples, "Folder of anchors files (default the shipped data/examples)");
  sub.add_option("--models", opt->models, "Folder of model packages (default data/models)");
  sub.add_option("--cad", opt->cad, "CAD folder (default the shipped data/cad or ~/.cache/voxscene/cad, imported from the installed catalogs if missing)");
  sub.add_option("--only", opt->only, "Only these examples (file stems: bedroom, shelf, ...)");
  return [opt, &common] {
    guardOutput(opt->out, OutputKind::kResults, {opt->examples, opt->models, opt->cad});
    opt->seed = common.seed;
    opt->threads = common.threads;  // the index and the renders
    applyRuntimeSettings(samplingThreads(common.threads, 1).torch_threads);  // sampling: one scene at a time
    opt->device = common.device;
    const DemoResult r = runDemo(*opt);
    std::fprintf(stderr, "\n%-12s %-40s %8s %8s  %s\n", "example", "scene", "placed", "seconds", "outputs");
    for (const auto& s : r.scenes) {
      std::fprintf(stderr, "%-12s %-40s %4zu/%-3zu %8.1f  %s\n", s.example.c_str(), s.scene_id.c_str(), s.placed, s.objects,
                  s.seconds, s.glb.string().c_str());
      for (const auto& p : s.pngs) std::fprintf(stderr, "%75s  %s\n", "", p.string().c_str());
    }
    std::fprintf(stderr, "\n%zu scenes in %.1f s (set-up: CAD folder and asset index %.1f s). Open the scene.glb files in "
                "any glTF viewer (e.g. Blender, https://gltf-viewer.donmccurdy.com).\n",
                r.scenes.size(), r.seconds, r.setup_seconds);
    // The page to look at it all: `voxscene report` over the demo's folders.
    ReportOptions ro;
    ro.results = opt->out;
    ro.out = opt->out / "report";
    ro.threads = common.threads;
    Json j = {{"out", opt->out.string()}, {"seconds", r.seconds}, {"setup_seconds", r.setup_seconds},
              {"scenes", Json::array()}, {"report", ""}};
    for (const auto& s : r.scenes) {
      Json pngs = Json::array();
      for (const auto& p : s.pngs) pngs.push_back(p.string());
      j["scenes"].push_back(Json{{"example", s.example}, {"scene_id", s.scene_id}, {"room_type", s.room_type},
                                 {"objects", s.objects}, {"placed", s.placed}, {"seconds", s.seconds},
                                 {"glb", s.glb.string()}, {"pngs", pngs}});
    }
    try {
      const ReportResult rep = writeHtmlReport(ro);
      std::fprintf(stderr, "Report: %s (open it in a browser: metrics, renders and a 3D viewer of each scene)\n",
                   rep.index.string().c_str());
      j["report"] = rep.index.string();
    } catch (const Error& e) {
      spdlog::warn("demo: no report ({})", e.what());
    }
    std::cout << j.dump() << "\n";
  };
}

}  // namespace voxscene::cli
