// Checkpoint plumbing the torch translation units of the models share (internal:
// include only where <torch/torch.h> already is).
#pragma once

#include <filesystem>
#include <string>

#include <torch/torch.h>

#include "voxscene/error.h"

namespace voxscene::detail {

// The "extra_json" entry of a checkpoint without building a model. `what` names the
// kind of checkpoint in errors ("VQ-VAE", "LDM").
inline std::string readCheckpointExtraJson(const std::filesystem::path& file, const std::string& what) {
  if (!std::filesystem::exists(file)) throw IoError(file.string() + ": no such checkpoint");
  try {
    torch::serialize::InputArchive ar;
    ar.load_from(file.string());
    c10::IValue extra;
    ar.read("extra_json", extra);
    return extra.toStringRef();
  } catch (const c10::Error& e) {
    throw FormatError(file.string() + ": not a " + what + " checkpoint (" + std::string(e.what_without_backtrace()) +
                      ")");
  }
}

// Module::load adopts the stored shapes silently: load, then compare every parameter
// and buffer with the shapes this module was built with.
inline void loadModuleChecked(torch::nn::Module& module, torch::serialize::InputArchive& ar,
                              const std::filesystem::path& file) {
  std::vector<std::vector<std::int64_t>> shapes;
  for (const auto& p : module.named_parameters()) shapes.push_back(p.value().sizes().vec());
  for (const auto& b : module.named_buffers()) shapes.push_back(b.value().sizes().vec());
  module.load(ar);
  std::size_t i = 0;
  auto check = [&](const std::string& name, const torch::Tensor& t) {
    if (t.sizes().vec() != shapes[i++])
      throw FormatError(file.string() + ": checkpoint of another model shape ('" + name + "' differs)");
  };
  for (const auto& p : module.named_parameters()) check(p.key(), p.value());
  for (const auto& b : module.named_buffers()) check(b.key(), b.value());
}

}  // namespace voxscene::detail
