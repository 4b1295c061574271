#include <iostream>

#include "cli/command.h"
#include "voxscene/eval/evaluate.h"
#include "voxscene/io/json_io.h"

namespace voxscene::cli {

Action setupEvaluate(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<EvaluateOptions>();
  auto out = std::make_shared<std::string>();
  sub.add_option("--results", opt->results, "A result folder, or a folder of them")->required();
  sub.add_option("--pitch", opt->pitch, "Evaluation voxel pitch s_e in metres (default 0.02 rooms, 0.012 shelves)");
  sub.add_option("--eta", opt->eta, "Floor-plan tolerance in metres");
  sub.add_option("--out", *out, "metrics.json to write")->required();
  return [opt, out, &common] {
    opt->threads = common.threads;
    const EvaluateResult r = evaluateResults(*opt);
    writeJsonFileAtomic(*out, r.toJson());
    std::cout << r.summary.dump() << "\n";
  };
}

}  // namespace voxscene::cli
