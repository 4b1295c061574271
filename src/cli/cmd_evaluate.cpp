// `voxscene evaluate`: the paper's metrics over result folders (eval/evaluate.h).
#include <iostream>

#include "cli/command.h"
#include "voxscene/error.h"
#include "voxscene/eval/evaluate.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/io/json_io.h"

namespace voxscene::cli {

Action setupEvaluate(CLI::App& sub, const CommonOptions& common) {
  auto opt = std::make_shared<EvaluateOptions>();
  auto out = std::make_shared<std::string>();
  sub.add_option("--results", opt->results, "A result folder, or a folder of them")->required();
  sub.add_option("--pitch", opt->pitch, "Evaluation voxel pitch s_e in metres (default 0.02 rooms, 0.012 shelves)")
      ->check(positive(1.0));
  auto origin = std::make_shared<std::vector<float>>();
  sub.add_option("--lattice-origin", *origin,
                 "X Y Z: the low corner of the evaluation lattice's voxel (0, 0, 0), metres (default 0 0 0); "
                 "another scorer's phase")
      ->expected(3)
      ->check(finiteIn(-1, 1));
  sub.add_option("--eta", opt->eta, "Floor-plan tolerance in metres")
      ->check(finiteIn(0, 10));
  sub.add_option("--gt", opt->gt,
                 "Ground-truth result folder(s) (voxscene gt-result), matched by scene_id: gt_iou, gt_top1, "
                 "gt_centre_error, gt_size_error")
      ->check(CLI::ExistingDirectory);
  sub.add_option("--future", opt->future,
                 "3D-FUTURE folder: true meshes of ground-truth objects known only by gt_model_id (with --gt)")
      ->check(CLI::ExistingDirectory);
  sub.add_option("--llm-bundle", opt->llm_bundle,
                 "Write the LLM assessment bundle (front render, four JSON blocks, prompt.txt) of every shelf scene "
                 "here");
  sub.add_option("--llm-image-size", opt->bundle.image_size, "Side of the bundle's front render in pixels")
      ->check(CLI::Range(16, 16384));
  sub.add_option("--inception", opt->distribution.inception,
                 "Inception TorchScript file (e.g. clean-fid's inception-2015-12-05.pt): FID and KID of the 256² "
                 "top-down renders against --fid-real or the --gt folders' renders")
      ->check(CLI::ExistingFile);
  sub.add_option("--fid-real", opt->distribution.real_pngs,
                 "Folder of real top-down PNGs for FID/KID (default: renders of the --gt folders)")
      ->check(CLI::ExistingDirectory);
  sub.add_option("--out", *out, "metrics.json to write")->required();
  return [opt, out, origin, &common] {
    std::vector<std::filesystem::path> inputs = {opt->results, opt->gt, opt->future, opt->distribution.inception,
                                                 opt->distribution.real_pngs};
    guardOutput(*out, OutputKind::kMetrics, inputs);
    if (!opt->llm_bundle.empty()) {
      inputs.push_back(*out);
      guardOutput(opt->llm_bundle, OutputKind::kLlmBundle, inputs, "--llm-bundle");
    }
    if (!origin->empty()) opt->lattice_origin = glm::vec3((*origin)[0], (*origin)[1], (*origin)[2]);
    if (!opt->future.empty() && opt->gt.empty()) throw ConfigError("evaluate: --future needs --gt");
    opt->threads = common.threads;
    opt->distribution.threads = common.threads;
    opt->distribution.device = common.device;
    // The renders FID/KID are computed on, kept beside metrics.json for a look.
    const std::filesystem::path o(*out);
    opt->distribution.renders = o.parent_path() / (o.stem().string() + "_topdown");
    opt->bundle.threads = common.threads;
    const EvaluateResult r = evaluateResults(*opt);
    writeJsonFileAtomic(*out, r.toJson());
    std::cout << r.summary.dump() << "\n";
    if (r.scenes.empty())
      throw Error("evaluate: no scene of " + opt->results.string() + " could be scored (" +
                  std::to_string(r.failures.size()) + " failed; reasons in " + *out + ")");
    if (!r.failures.empty())
      throw Error("evaluate: " + std::to_string(r.failures.size()) + " failures (scenes or stages); the means are over " +
                  std::to_string(r.scenes.size()) + " scored scenes; the failures are listed in " + *out);
  };
}

}  // namespace voxscene::cli
