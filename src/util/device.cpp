#include "voxscene/util/device.h"

#include "voxscene/error.h"

namespace voxscene {

Device parseDevice(const std::string& name, const std::string& where) {
  if (name == "cpu") return Device::kCpu;
  if (name == "cuda") return Device::kCuda;
  throw ConfigError(where + ": '" + name + "' is neither cpu nor cuda");
}

}  // namespace voxscene
