#include <iostream>

#include "cli/command.h"
#include "voxscene/util/runtime.h"

namespace voxscene::cli {

Action setupDoctor(CLI::App& sub, const CommonOptions&) {
  return [] {
    const RuntimeReport r = runtimeReport();
    std::cout << "voxscene " << VOXSCENE_VERSION << "\n" << r.toString() << "\n";
  };
}

}  // namespace voxscene::cli
