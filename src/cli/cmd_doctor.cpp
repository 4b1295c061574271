#include <iostream>

#include "cli/command.h"
#include "voxscene/io/class_table.h"
#include "voxscene/model/model_package.h"
#include "voxscene/util/data_dir.h"
#include "voxscene/util/runtime.h"

namespace voxscene::cli {

Action setupDoctor(CLI::App& sub, const CommonOptions&) {
  return [] {
    const RuntimeReport r = runtimeReport();
    std::cout << "voxscene " << VOXSCENE_VERSION << "\n" << r.toString() << "\n";
    std::cout << "data: " << dataDir().string() << " (configs " << configsDir().string() << ", models "
              << modelsDir().string() << ")\n";
  };
}

}  // namespace voxscene::cli
