#include <iostream>

#include "cli/command.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/model/model_package.h"

namespace voxscene::cli {

Action setupExportModel(CLI::App& sub, const CommonOptions& /*common*/) {
  auto opt = std::make_shared<ExportModelOptions>();
  sub.add_option("--ldm", opt->ldm_run, "Run folder of `voxscene train-ldm`")->required();
  sub.add_option("--vqvae", opt->vqvae_run, "VQ-VAE run folder (default: the one the LDM was trained on)");
  sub.add_option("--out", opt->out, "Package folder to write (model.json, ldm.pt, vqvae.pt, config.json)")->required();
  sub.add_option("--name", opt->name, "Package name (default: the folder's name)");
  sub.add_option("--room-type", opt->room_types, "Room type it serves (repeat: --room-type livingroom "
                                                 "--room-type diningroom)")
      ->required();
  sub.add_option("--validation", opt->validation, "JSON output of eval-ldm / eval-vqvae to keep in model.json "
                                                  "(repeatable; keyed by file stem)");
  return [opt] {
    std::vector<std::filesystem::path> inputs = {opt->ldm_run, opt->vqvae_run};
    inputs.insert(inputs.end(), opt->validation.begin(), opt->validation.end());
    guardOutput(opt->out, OutputKind::kModelPackage, inputs);
    const Json info = exportModelPackage(*opt);
    std::cout << Json{{"out", opt->out.string()},
                      {"name", info.at("name")},
                      {"room_types", info.at("room_types")},
                      {"bytes", info.at("bytes")},
                      {"ldm_steps", info.at("ldm").at("steps")},
                      {"vqvae_steps", info.at("vqvae").at("steps")}}
                     .dump()
              << "\n";
  };
}

}  // namespace voxscene::cli
