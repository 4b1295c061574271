// `voxscene report RESULTS --out DIR`: the HTML page over result folders.
#include <iostream>

#include "cli/command.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/io/json_io.h"
#include "voxscene/report/html_report.h"

namespace voxscene::cli {

Action setupReport(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<ReportOptions>();
  sub.add_option("results", opt->results, "A result folder, or a folder of them (e.g. generate's or demo's --out)")
      ->required();
  sub.add_option("--out", opt->out, "Output folder: index.html, three/, scenes/ (replaced as a whole)")->required();
  sub.add_option("--three", opt->three, "Folder with three.min.js, GLTFLoader.js, OrbitControls.js "
                                        "(default: data/web/three, installed by scripts/setup.sh)");
  sub.add_option("--size", opt->image_size, "Pixels of the renders")->capture_default_str()->check(CLI::Range(32, 4096));
  return [opt, &common] {
    guardOutput(opt->out, OutputKind::kReport, {opt->results, opt->three});
    opt->threads = common.threads;
    const ReportResult r = writeHtmlReport(*opt);
    std::cout << toJson(r).dump() << "\n";
  };
}

}  // namespace voxscene::cli
