#include "cli/command.h"

namespace voxscene::cli {

const std::vector<Command>& commandTable() {
  static const std::vector<Command> table = {
      {"doctor", "Print the version and the runtime settings in force (threads, BLAS, malloc)", setupDoctor},
      {"assets", "CAD database tools: import-sh3d", setupAssets},
      {"voxelize", "Voxelize 3D-FRONT rooms into OpenVDB instance grids", setupVoxelize},
      {"synth", "Synthetic 3D-FRONT scenes and anchors furnished from a CAD folder", setupSynth},
      {"voxelize-mesh", "Voxelize one mesh into an OpenVDB occupancy grid", setupVoxelizeMesh},
  };
  return table;
}

}  // namespace voxscene::cli
