// The torch::Device of a Device, for the translation units that include torch.
#pragma once

#include <torch/torch.h>

#include "voxscene/error.h"
#include "voxscene/util/device.h"

namespace voxscene {

// Throws ConfigError for kCuda when this libtorch sees no CUDA device.
inline torch::Device torchDevice(Device device) {
  if (device == Device::kCpu) return torch::Device(torch::kCPU);
  if (!torch::cuda::is_available())
    throw ConfigError("device cuda: this libtorch sees no CUDA device (a CPU build, or no GPU visible)");
  return torch::Device(torch::kCUDA);
}

}  // namespace voxscene
