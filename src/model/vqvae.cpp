// The one translation unit of the VQ-VAE that includes torch (compile time: LIBS.md).
#include "voxscene/model/vqvae.h"

#include <cmath>
#include <cstring>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/util/random.h"
#include "model/data_parallel_tensors.h"
#include "model/torch_checkpoint.h"
#include "util/torch_device.h"

namespace voxscene {

VqvaeBatch makeVqvaeBatch(const std::vector<LocalBlock>& blocks) {
  VqvaeBatch b;
  b.batch = static_cast<int>(blocks.size());
  if (blocks.empty()) return b;
  b.size = blocks.front().size;
  const std::size_t n = blocks.front().voxels();
  b.state.reserve(n * blocks.size());
  b.sdf.reserve(n * blocks.size());
  for (const LocalBlock& lb : blocks) {
    if (lb.size != b.size || lb.voxels() != n || lb.sdf_sq.size() != n)
      throw FormatError("makeVqvaeBatch: blocks of different sizes (" + std::to_string(lb.size) + " vs " +
                        std::to_string(b.size) + ")");
    b.state.insert(b.state.end(), lb.state.begin(), lb.state.end());
    const std::vector<float> s = lb.sdfValues();
    b.sdf.insert(b.sdf.end(), s.begin(), s.end());
  }
  return b;
}

namespace {

// Largest group count <= 8 that divides the channels.
int groupsFor(int channels) {
  for (int g = 8; g > 1; --g)
    if (channels % g == 0) return g;
  return 1;
}

torch::nn::Sequential normAct(torch::nn::Sequential seq, int channels) {
  seq->push_back(torch::nn::GroupNorm(torch::nn::GroupNormOptions(groupsFor(channels), channels)));
  seq->push_back(torch::nn::SiLU());
  return seq;
}

torch::nn::Conv3d conv(int in, int out, int k, int stride = 1) {
  return torch::nn::Conv3d(torch::nn::Conv3dOptions(in, out, k).stride(stride).padding(k / 2));
}

struct NetImpl : torch::nn::Module {
  NetImpl(const VqvaeConfig& c) {
    const int C = c.base_channels, C2 = 2 * c.base_channels, Ch = std::max(1, c.base_channels / 2);
    const int D = c.code_dim, M = c.codebook_size;
    // Encoder: K -> K/2 -> K/4 (strided 3^3 convolutions).
    torch::nn::Sequential e;
    e->push_back(conv(4, C, 3));
    e = normAct(e, C);
    e->push_back(conv(C, C2, 3, 2));
    e = normAct(e, C2);
    e->push_back(conv(C2, C2, 3, 2));
    e = normAct(e, C2);
    e->push_back(conv(C2, C2, 3));
    e = normAct(e, C2);
    e->push_back(conv(C2, D, 1));
    enc = register_module("enc", e);
    // Decoder: K/4 -> K/2 -> K (transposed 4^3 convolutions, stride 2).
    torch::nn::Sequential d;
    d->push_back(conv(D, C2, 3));
    d = normAct(d, C2);
    d->push_back(conv(C2, C2, 3));
    d = normAct(d, C2);
    d->push_back(torch::nn::ConvTranspose3d(torch::nn::ConvTranspose3dOptions(C2, C, 4).stride(2).padding(1)));
    d = normAct(d, C);
    d->push_back(torch::nn::ConvTranspose3d(torch::nn::ConvTranspose3dOptions(C, Ch, 4).stride(2).padding(1)));
    d = normAct(d, Ch);
    dec = register_module("dec", d);
    state_head = register_module("state_head", conv(Ch, 3, 3));
    sdf_head = register_module("sdf_head", conv(Ch, 1, 3));
    embed = register_buffer("embed", torch::randn({M, D}));
    ema_count = register_buffer("ema_count", torch::ones({M}));
    ema_sum = register_buffer("ema_sum", embed.clone());
    initialised = register_buffer("initialised", torch::zeros({1}));
  }
  torch::nn::Sequential enc{nullptr}, dec{nullptr};
  torch::nn::Conv3d state_head{nullptr}, sdf_head{nullptr};
  torch::Tensor embed, ema_count, ema_sum, initialised;
};
TORCH_MODULE(Net);

struct Forward {
  torch::Tensor z_e, flat, idx, logits, sdf_pred, target, sdf_scaled;
  torch::Tensor ce, commit, sdf_l1, loss;
};

}  // namespace

struct VqvaeModel::Impl {
  VqvaeConfig cfg;
  int K = 0, T = 0;
  torch::Device device{torch::kCPU};
  mutable Net net{nullptr};  // forward passes of const queries
  std::unique_ptr<torch::optim::Adam> opt;
  const DataParallel* dp = nullptr;
  std::uint64_t seed = 0;
  std::int64_t step = 0;

  // The generator of this step's codebook draws (initialisation, dead-code restarts):
  // seeded by (seed, step), so a resumed run draws what the uninterrupted one would.
  at::Generator stepGenerator() const {
    return at::make_generator<at::CPUGeneratorImpl>(mixSeed(seed, static_cast<std::uint64_t>(step)));
  }

  std::pair<torch::Tensor, torch::Tensor> inputs(const VqvaeBatch& b) const {
    const std::int64_t n = static_cast<std::int64_t>(b.batch) * K * K * K;
    if (b.size != K || static_cast<std::int64_t>(b.state.size()) != n ||
        static_cast<std::int64_t>(b.sdf.size()) != n)
      throw FormatError("VQ-VAE batch: expected " + std::to_string(b.batch) + " blocks of " + std::to_string(K) +
                        "^3 voxels, got size " + std::to_string(b.size));
    auto st = torch::from_blob(const_cast<std::uint8_t*>(b.state.data()), {b.batch, K, K, K}, torch::kUInt8)
                  .to(torch::kLong)
                  .clamp(0, 2)
                  .to(device);
    auto sdf = torch::from_blob(const_cast<float*>(b.sdf.data()), {b.batch, 1, K, K, K}, torch::kFloat32)
                   .to(device) /
               static_cast<float>(T);
    return {st, sdf};
  }

  torch::Tensor quantise(const torch::Tensor& flat) const {
    auto d = flat.pow(2).sum(1, true) - 2 * flat.mm(net->embed.t()) + net->embed.pow(2).sum(1).unsqueeze(0);
    return d.argmin(1);
  }

  // Full forward pass; `init_codebook` seeds the codebook from this batch's z_e.
  Forward forward(const VqvaeBatch& b, bool init_codebook) const {
    Forward f;
    auto [st, sdf] = inputs(b);
    f.target = st;
    f.sdf_scaled = sdf;
    auto x = torch::cat({torch::one_hot(st, 3).permute({0, 4, 1, 2, 3}).to(torch::kFloat32), sdf}, 1);
    f.z_e = net->enc->forward(x);
    const int D = cfg.code_dim;
    f.flat = f.z_e.permute({0, 2, 3, 4, 1}).reshape({-1, D});
    if (init_codebook) {
      torch::NoGradGuard ng;
      const auto all = detail::allGatherRows(dp, f.flat.detach(), "the codebook initialisation");
      auto gen = stepGenerator();
      auto pick = torch::randint(all.size(0), {cfg.codebook_size}, gen, torch::TensorOptions().dtype(torch::kLong))
                      .to(device);
      auto rows = all.index_select(0, pick);
      rows = rows + 0.01 * torch::randn(rows.sizes(), gen, torch::kFloat32).to(device);
      net->embed.copy_(rows);
      net->ema_sum.copy_(rows);
      net->ema_count.fill_(1.0);
      net->initialised.fill_(1.0);
    }
    f.idx = quantise(f.flat.detach());
    auto zq_flat = net->embed.index_select(0, f.idx);
    const int k = K / 4;
    auto zq = zq_flat.reshape({b.batch, k, k, k, D}).permute({0, 4, 1, 2, 3});
    f.commit = cfg.commitment * torch::mse_loss(f.z_e, zq.detach());
    auto zst = f.z_e + (zq - f.z_e).detach();  // straight-through estimator
    auto h = net->dec->forward(zst);
    f.logits = net->state_head->forward(h);
    f.ce = torch::nn::functional::cross_entropy(f.logits, st);
    f.loss = f.ce + f.commit;
    if (cfg.sdf_head) {
      f.sdf_pred = net->sdf_head->forward(h);
      f.sdf_l1 = torch::l1_loss(f.sdf_pred, sdf);
      f.loss = f.loss + cfg.sdf_weight * f.sdf_l1;
    } else {
      f.sdf_l1 = torch::zeros({}, torch::TensorOptions().device(device));
    }
    return f;
  }

  // The batch's stats; with a group, the group's (the means averaged over the ranks,
  // the code usage summed).
  VqvaeStats stats(const Forward& f, const DataParallel* group = nullptr) const {
    torch::NoGradGuard ng;
    auto accuracy = (f.logits.argmax(1) == f.target).to(torch::kFloat32).mean();
    const auto means = detail::meanOverRanks(
        group,
        torch::stack({f.loss.detach(), f.ce.detach(), f.commit.detach(), f.sdf_l1.detach(), accuracy}).to(torch::kCPU),
        "the stats all-reduce");
    std::vector<torch::Tensor> usage{torch::bincount(f.idx, {}, cfg.codebook_size).to(torch::kFloat32).to(torch::kCPU)};
    detail::allReduceSum(group, usage, "the code usage all-reduce");
    VqvaeStats s;
    s.loss = means[0].item<double>();
    s.ce = means[1].item<double>();
    s.commitment = means[2].item<double>();
    s.sdf_l1 = means[3].item<double>() * T;
    s.accuracy = means[4].item<double>();
    auto p = usage[0] / usage[0].sum();
    s.perplexity = std::exp(-(p * torch::log(p + 1e-10f)).sum().item<double>());
    return s;
  }

  int emaUpdate(const Forward& f) {
    torch::NoGradGuard ng;
    const int M = cfg.codebook_size;
    const float decay = cfg.ema_decay;
    auto flat = f.flat.detach();
    auto onehot = torch::one_hot(f.idx, M).to(torch::kFloat32);
    std::vector<torch::Tensor> sums{onehot.sum(0), onehot.t().mm(flat)};
    detail::allReduceSum(dp, sums, "the codebook statistics all-reduce");
    net->ema_count.mul_(decay).add_(sums[0], 1.0 - decay);
    net->ema_sum.mul_(decay).add_(sums[1], 1.0 - decay);
    auto n = net->ema_count.sum();
    const float eps = 1e-5f;
    auto smoothed = (net->ema_count + eps) / (n + M * eps) * n;
    net->embed.copy_(net->ema_sum / smoothed.unsqueeze(1));
    // Dead-code restarts at random encoder outputs of this batch.
    auto dead = (net->ema_count < cfg.dead_code_threshold).nonzero().squeeze(1);
    const int nd = static_cast<int>(dead.size(0));
    if (nd > 0) {
      const auto all = detail::allGatherRows(dp, flat, "the dead-code restart");
      auto gen = stepGenerator();
      auto pick = torch::randint(all.size(0), {nd}, gen, torch::TensorOptions().dtype(torch::kLong)).to(device);
      auto rows = all.index_select(0, pick);
      net->embed.index_copy_(0, dead, rows);
      net->ema_sum.index_copy_(0, dead, rows);
      net->ema_count.index_fill_(0, dead, 1.0);
    }
    return nd;
  }
};

VqvaeModel::VqvaeModel(const VqvaeConfig& cfg, int block_size, int sdf_truncation, Device device,
                       std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  cfg.validate("vqvae");
  if (block_size < 4 || block_size % 4 != 0)
    throw ConfigError("vqvae: block size " + std::to_string(block_size) + " must be a positive multiple of 4");
  if (sdf_truncation < 1) throw ConfigError("vqvae: sdf_truncation must be at least 1");
  impl_->device = torchDevice(device);
  impl_->cfg = cfg;
  impl_->K = block_size;
  impl_->T = sdf_truncation;
  impl_->seed = seed;
  torch::manual_seed(seed);
  impl_->net = Net(cfg);
  impl_->net->to(impl_->device);
  impl_->opt = std::make_unique<torch::optim::Adam>(impl_->net->parameters(),
                                                    torch::optim::AdamOptions(cfg.learning_rate));
}

VqvaeModel::~VqvaeModel() = default;
VqvaeModel::VqvaeModel(VqvaeModel&&) noexcept = default;
VqvaeModel& VqvaeModel::operator=(VqvaeModel&&) noexcept = default;

const VqvaeConfig& VqvaeModel::config() const { return impl_->cfg; }
int VqvaeModel::blockSize() const { return impl_->K; }
int VqvaeModel::latentSize() const { return impl_->K / 4; }
std::int64_t VqvaeModel::step() const { return impl_->step; }

double VqvaeModel::encoderFlops() const {
  const double C = impl_->cfg.base_channels, C2 = 2 * C, D = impl_->cfg.code_dim, K = impl_->K;
  auto v = [](double r) { return r * r * r; };
  return 2 * (27 * 4 * C * v(K) + 27 * C * C2 * v(K / 2) + 27 * C2 * C2 * v(K / 4) * 2 + C2 * D * v(K / 4));
}

double VqvaeModel::decoderFlops() const {
  const double C = impl_->cfg.base_channels, C2 = 2 * C, Ch = std::max(1, impl_->cfg.base_channels / 2);
  const double D = impl_->cfg.code_dim, K = impl_->K;
  auto v = [](double r) { return r * r * r; };
  // Transposed 4^3 stride-2 convolutions: every input voxel meets 64 kernel taps.
  const double heads = 27 * Ch * (3 + (impl_->cfg.sdf_head ? 1 : 0)) * v(K);
  return 2 * (27 * D * C2 * v(K / 4) + 27 * C2 * C2 * v(K / 4) + 64 * C2 * C * v(K / 4) + 64 * C * Ch * v(K / 2) +
              heads);
}

std::int64_t VqvaeModel::parameterCount() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

VqvaeStats VqvaeModel::trainStep(const VqvaeBatch& batch) {
  Impl& m = *impl_;
  m.net->train();
  const bool init = m.net->initialised.item<float>() == 0.f;
  Forward f = m.forward(batch, init);
  m.opt->zero_grad();
  f.loss.backward();
  detail::averageGradients(m.dp, m.net->parameters());
  m.opt->step();
  VqvaeStats s = m.stats(f, m.dp);
  s.dead_restarts = m.emaUpdate(f);
  ++m.step;
  return s;
}

void VqvaeModel::setDataParallel(const DataParallel* dp) { impl_->dp = dp; }

VqvaeStats VqvaeModel::evaluate(const VqvaeBatch& batch) const {
  torch::NoGradGuard ng;
  impl_->net->eval();
  return impl_->stats(impl_->forward(batch, false));
}

VqvaeReconstruction VqvaeModel::reconstruct(const VqvaeBatch& batch) const {
  torch::NoGradGuard ng;
  impl_->net->eval();
  Forward f = impl_->forward(batch, false);
  VqvaeReconstruction r;
  auto st = f.logits.argmax(1).to(torch::kUInt8).to(torch::kCPU).contiguous();
  r.state.assign(st.data_ptr<std::uint8_t>(), st.data_ptr<std::uint8_t>() + st.numel());
  if (impl_->cfg.sdf_head) {
    auto s = (f.sdf_pred * static_cast<float>(impl_->T)).to(torch::kCPU).contiguous();
    r.sdf.assign(s.data_ptr<float>(), s.data_ptr<float>() + s.numel());
  } else {
    r.sdf.assign(r.state.size(), 0.f);
  }
  auto idx = f.idx.to(torch::kCPU).contiguous();
  r.codes.assign(idx.data_ptr<std::int64_t>(), idx.data_ptr<std::int64_t>() + idx.numel());
  return r;
}

std::vector<float> VqvaeModel::encode(const VqvaeBatch& batch) const {
  torch::NoGradGuard ng;
  impl_->net->eval();
  auto [st, sdf] = impl_->inputs(batch);
  auto x = torch::cat({torch::one_hot(st, 3).permute({0, 4, 1, 2, 3}).to(torch::kFloat32), sdf}, 1);
  auto z = impl_->net->enc->forward(x).to(torch::kCPU).contiguous();
  return std::vector<float>(z.data_ptr<float>(), z.data_ptr<float>() + z.numel());
}

std::vector<float> VqvaeModel::encodeQuantised(const VqvaeBatch& batch) const {
  torch::NoGradGuard ng;
  const Impl& m = *impl_;
  m.net->eval();
  auto [st, sdf] = m.inputs(batch);
  auto x = torch::cat({torch::one_hot(st, 3).permute({0, 4, 1, 2, 3}).to(torch::kFloat32), sdf}, 1);
  auto z_e = m.net->enc->forward(x);
  const int D = m.cfg.code_dim, k = m.K / 4;
  auto idx = m.quantise(z_e.permute({0, 2, 3, 4, 1}).reshape({-1, D}));
  auto zq = m.net->embed.index_select(0, idx).reshape({batch.batch, k, k, k, D}).permute({0, 4, 1, 2, 3});
  auto z = zq.to(torch::kCPU).contiguous();
  return std::vector<float>(z.data_ptr<float>(), z.data_ptr<float>() + z.numel());
}

VqvaeReconstruction VqvaeModel::decodeLatents(const std::vector<float>& latents, int batch) const {
  torch::NoGradGuard ng;
  const Impl& m = *impl_;
  m.net->eval();
  const int D = m.cfg.code_dim, k = m.K / 4;
  if (static_cast<std::int64_t>(latents.size()) != static_cast<std::int64_t>(batch) * D * k * k * k)
    throw FormatError("decodeLatents: expected " + std::to_string(batch) + " x " + std::to_string(D) + " x " +
                      std::to_string(k) + "^3 values, got " + std::to_string(latents.size()));
  auto z = torch::from_blob(const_cast<float*>(latents.data()), {batch, D, k, k, k}, torch::kFloat32).to(m.device);
  auto idx = m.quantise(z.permute({0, 2, 3, 4, 1}).reshape({-1, D}));
  auto zq = m.net->embed.index_select(0, idx).reshape({batch, k, k, k, D}).permute({0, 4, 1, 2, 3});
  auto h = m.net->dec->forward(zq);
  VqvaeReconstruction r;
  auto st = m.net->state_head->forward(h).argmax(1).to(torch::kUInt8).to(torch::kCPU).contiguous();
  r.state.assign(st.data_ptr<std::uint8_t>(), st.data_ptr<std::uint8_t>() + st.numel());
  if (m.cfg.sdf_head) {
    auto s = (m.net->sdf_head->forward(h) * static_cast<float>(m.T)).to(torch::kCPU).contiguous();
    r.sdf.assign(s.data_ptr<float>(), s.data_ptr<float>() + s.numel());
  } else {
    r.sdf.assign(r.state.size(), 0.f);
  }
  auto ic = idx.to(torch::kCPU).contiguous();
  r.codes.assign(ic.data_ptr<std::int64_t>(), ic.data_ptr<std::int64_t>() + ic.numel());
  return r;
}

double VqvaeModel::codebookPerplexity() const {
  torch::NoGradGuard ng;
  auto c = impl_->net->ema_count;
  auto p = c / c.sum();
  return std::exp(-(p * torch::log(p + 1e-10f)).sum().item<double>());
}

void VqvaeModel::save(const std::filesystem::path& file, const std::string& extra_json) const {
  torch::serialize::OutputArchive ar;
  impl_->net->save(ar);
  detail::writeWeightsDigest(ar, detail::weightsDigest({impl_->net.get()}, false));
  detail::saveTrainingState(ar, *impl_->opt, impl_->step, extra_json, file);
}

void VqvaeModel::saveWeights(const std::filesystem::path& file, const std::string& extra_json) const {
  torch::serialize::OutputArchive ar;
  detail::writeWeights(ar, *impl_->net);
  detail::writeWeightsDigest(ar, detail::weightsDigest({impl_->net.get()}, true));
  detail::saveWeightsOnly(ar, impl_->step, extra_json, file);
}

std::string VqvaeModel::load(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw IoError(file.string() + ": no such checkpoint");
  try {
    torch::serialize::InputArchive ar;
    ar.load_from(file.string(), impl_->device);
    if (detail::isWeightsOnly(ar)) {
      detail::readWeights(ar, *impl_->net, file);
      detail::checkWeightsDigest(ar, {impl_->net.get()}, true, file);
      return detail::loadTrainingState(ar, *impl_->opt, impl_->step);
    }
    detail::loadModuleChecked(*impl_->net, ar, file);
    detail::checkWeightsDigest(ar, {impl_->net.get()}, false, file);
    return detail::loadTrainingState(ar, *impl_->opt, impl_->step);
  } catch (const c10::Error& e) {
    throw FormatError(file.string() + ": not a VQ-VAE checkpoint of this shape (" +
                      std::string(e.what_without_backtrace()) + ")");
  }
}

std::string VqvaeModel::readCheckpointExtra(const std::filesystem::path& file) {
  return detail::readCheckpointExtraJson(file, "VQ-VAE");
}

}  // namespace voxscene
