// Where the torch parts run: the models (VQ-VAE, LDM) and the Inception features.
#pragma once

#include <string>

namespace voxscene {

enum class Device { kCpu, kCuda };

// "cpu" | "cuda". Throws ConfigError naming `where` and the value otherwise.
Device parseDevice(const std::string& name, const std::string& where = "device");

}  // namespace voxscene
