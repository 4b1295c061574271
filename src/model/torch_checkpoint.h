// Checkpoint plumbing the torch translation units of the models share (internal:
// include only where <torch/torch.h> already is).
#pragma once

#include <filesystem>
#include <sstream>
#include <string>

#include <torch/torch.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/util/checksum.h"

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

// The SHA-256 a checkpoint carries of its own weights (crash-safe: it is inside the one
// file written atomically): every parameter (float16 where `half_params`, as
// weights-only files store them) and buffer of `modules`, with names, dtypes and shapes.
inline std::string weightsDigest(const std::vector<const torch::nn::Module*>& modules, bool half_params) {
  torch::NoGradGuard no_grad;
  Sha256 h;
  auto add = [&](std::size_t m, const std::string& name, torch::Tensor t) {
    t = t.detach().to(torch::kCPU).contiguous();
    h.update(std::to_string(m) + "/" + name + ":" + std::string(c10::toString(t.scalar_type())));
    for (const std::int64_t d : t.sizes()) h.update(&d, sizeof d);
    h.update(t.data_ptr(), t.nbytes());
  };
  for (std::size_t m = 0; m < modules.size(); ++m) {
    for (const auto& p : modules[m]->named_parameters())
      add(m, p.key(), half_params ? p.value().to(torch::kHalf) : p.value());
    for (const auto& b : modules[m]->named_buffers()) add(m, b.key(), b.value());
  }
  return h.hex();
}

inline void writeWeightsDigest(torch::serialize::OutputArchive& ar, const std::string& digest) {
  ar.write("weights_sha256", c10::IValue(digest));
}

// After loading: the weights now in `modules` must have the digest the file carries
// (files written before digests existed have none and are accepted).
inline void checkWeightsDigest(torch::serialize::InputArchive& ar, const std::vector<const torch::nn::Module*>& modules,
                               bool half_params, const std::filesystem::path& file) {
  c10::IValue stored;
  if (!ar.try_read("weights_sha256", stored)) return;
  if (!stored.isString() || stored.toStringRef() != weightsDigest(modules, half_params))
    throw FormatError(file.string() +
                      ": the weights do not match the SHA-256 stored with them (the file is corrupt or was edited)");
}

// What every checkpoint ends with, full or weights only: the step and the run's extra
// JSON; then the archive is written atomically to `file`.
inline void saveStepAndExtra(torch::serialize::OutputArchive& ar, std::int64_t step, const std::string& extra_json,
                             const std::filesystem::path& file) {
  ar.write("step", torch::tensor(step, torch::kLong));
  ar.write("extra_json", c10::IValue(extra_json));
  // Into memory, then writeFileAtomic: every write of it checked (a full disk is an error,
  // not a truncated checkpoint).
  std::ostringstream bytes(std::ios::binary);
  ar.save_to(bytes);
  writeFileAtomic(file, bytes.str());
}

// The training state every checkpoint carries beside the weights: the optimiser, the
// step and the run's extra JSON.
inline void saveTrainingState(torch::serialize::OutputArchive& ar, const torch::optim::Optimizer& opt,
                              std::int64_t step, const std::string& extra_json, const std::filesystem::path& file) {
  torch::serialize::OutputArchive opt_ar;
  opt.save(opt_ar);
  ar.write("optimizer", opt_ar);
  saveStepAndExtra(ar, step, extra_json, file);
}

// Reads what saveTrainingState wrote (the optimiser only where present); returns the
// extra JSON.
inline std::string loadTrainingState(torch::serialize::InputArchive& ar, torch::optim::Optimizer& opt,
                                     std::int64_t& step) {
  torch::serialize::InputArchive opt_ar;
  if (ar.try_read("optimizer", opt_ar)) opt.load(opt_ar);
  torch::Tensor st;
  ar.read("step", st);
  step = st.item<std::int64_t>();
  c10::IValue extra;
  ar.read("extra_json", extra);
  return extra.toStringRef();
}

// Weights-only files (the shipped models): every parameter in float16 (half the
// bytes; the model still runs in float32) and every buffer as it is, flat under the
// module's dotted names, beside a "weights_only" marker, the step and the extra JSON.
// No optimiser state: such a file samples, and a training run started from it begins
// with a fresh optimiser.
inline void writeWeights(torch::serialize::OutputArchive& ar, const torch::nn::Module& module) {
  for (const auto& p : module.named_parameters()) ar.write(p.key(), p.value().detach().to(torch::kHalf));
  for (const auto& b : module.named_buffers()) ar.write(b.key(), b.value().detach(), /*is_buffer=*/true);
}

inline void saveWeightsOnly(torch::serialize::OutputArchive& ar, std::int64_t step, const std::string& extra_json,
                            const std::filesystem::path& file) {
  ar.write("weights_only", torch::tensor(1, torch::kLong));
  saveStepAndExtra(ar, step, extra_json, file);
}

inline bool isWeightsOnly(torch::serialize::InputArchive& ar) {
  torch::Tensor marker;
  return ar.try_read("weights_only", marker);
}

// Copies what writeWeights wrote into `module` (converting to its dtype and device),
// checking every name and shape.
inline void readWeights(torch::serialize::InputArchive& ar, torch::nn::Module& module,
                        const std::filesystem::path& file) {
  torch::NoGradGuard no_grad;
  auto copy = [&](const std::string& name, torch::Tensor& dst, bool is_buffer) {
    torch::Tensor t;
    if (!ar.try_read(name, t, is_buffer)) throw FormatError(file.string() + ": no weights for '" + name + "'");
    if (t.sizes() != dst.sizes())
      throw FormatError(file.string() + ": checkpoint of another model shape ('" + name + "' differs)");
    dst.copy_(t);
  };
  for (auto& p : module.named_parameters()) copy(p.key(), p.value(), false);
  for (auto& b : module.named_buffers()) copy(b.key(), b.value(), true);
}

}  // namespace voxscene::detail
