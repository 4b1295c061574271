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
    // The report for the eye on stderr, the same facts as one JSON result on stdout.
    std::cerr << "voxscene " << VOXSCENE_VERSION << "\n" << r.toString() << "\n";
    std::cerr << "data: " << dataDir().string() << " (configs " << configsDir().string() << ", models "
              << modelsDir().string() << ")\n";
    std::cout << Json{{"version", VOXSCENE_VERSION},
                      {"torch_version", r.torch_version},
                      {"torch_threads", r.torch_threads},
                      {"hardware_threads", r.hardware_threads},
                      {"blas_library", r.blas_library},
                      {"blas_is_openblas", r.blas_is_openblas},
                      {"malloc_tuned", r.malloc_tuned},
                      {"cuda_available", r.cuda_available},
                      {"data", dataDir().string()},
                      {"configs", configsDir().string()},
                      {"models", modelsDir().string()}}
                     .dump()
              << "\n";
  };
}

}  // namespace voxscene::cli
