// The one translation unit of the LDM that includes torch (compile time: LIBS.md).
#include "voxscene/model/ldm.h"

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

namespace {

int groupsFor(int channels) {
  for (int g = 8; g > 1; --g)
    if (channels % g == 0) return g;
  return 1;
}

// Counts 2 x multiply-adds of the convolutions as the network is built.
struct FlopCounter {
  double flops = 0;
  void conv(int in, int out, int k, int res_out) {
    flops += 2.0 * k * k * k * in * out * std::pow(static_cast<double>(res_out), 3);
  }
};

torch::nn::Conv3d conv3(int in, int out, int stride = 1) {
  return torch::nn::Conv3d(torch::nn::Conv3dOptions(in, out, 3).stride(stride).padding(1));
}
torch::nn::Conv3d conv1(int in, int out) { return torch::nn::Conv3d(torch::nn::Conv3dOptions(in, out, 1)); }
torch::nn::GroupNorm norm(int c) { return torch::nn::GroupNorm(torch::nn::GroupNormOptions(groupsFor(c), c)); }

struct ResBlockImpl : torch::nn::Module {
  ResBlockImpl(int in, int out, int temb, int res, FlopCounter& fc) {
    n1 = register_module("n1", norm(in));
    c1 = register_module("c1", conv3(in, out));
    t = register_module("t", torch::nn::Linear(temb, out));
    n2 = register_module("n2", norm(out));
    c2 = register_module("c2", conv3(out, out));
    fc.conv(in, out, 3, res);
    fc.conv(out, out, 3, res);
    if (in != out) {
      skip = register_module("skip", conv1(in, out));
      fc.conv(in, out, 1, res);
    }
  }
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& temb) {
    auto h = c1(torch::silu(n1(x)));
    h = h + t(temb).view({h.size(0), h.size(1), 1, 1, 1});
    h = c2(torch::silu(n2(h)));
    return h + (skip ? skip(x) : x);
  }
  torch::nn::GroupNorm n1{nullptr}, n2{nullptr};
  torch::nn::Conv3d c1{nullptr}, c2{nullptr}, skip{nullptr};
  torch::nn::Linear t{nullptr};
};
TORCH_MODULE(ResBlock);

// Single-head self-attention over the voxels of the coarsest level.
struct AttentionImpl : torch::nn::Module {
  AttentionImpl(int c, int res, FlopCounter& fc) : channels(c) {
    n = register_module("n", norm(c));
    qkv = register_module("qkv", conv1(c, 3 * c));
    proj = register_module("proj", conv1(c, c));
    fc.conv(c, 3 * c, 1, res);
    fc.conv(c, c, 1, res);
    const double tokens = std::pow(static_cast<double>(res), 3);
    fc.flops += 2.0 * 2.0 * tokens * tokens * c;
  }
  torch::Tensor forward(const torch::Tensor& x) {
    const auto B = x.size(0);
    auto q = qkv(n(x)).reshape({B, 3, channels, -1});
    auto qs = q.select(1, 0), ks = q.select(1, 1), vs = q.select(1, 2);  // B C N
    auto w = torch::softmax(torch::bmm(qs.transpose(1, 2), ks) / std::sqrt(static_cast<double>(channels)), -1);
    auto o = torch::bmm(vs, w.transpose(1, 2)).reshape(x.sizes());
    return x + proj(o);
  }
  int channels;
  torch::nn::GroupNorm n{nullptr};
  torch::nn::Conv3d qkv{nullptr}, proj{nullptr};
};
TORCH_MODULE(Attention);

struct UNetImpl : torch::nn::Module {
  UNetImpl(const LdmConfig& c, const LdmShape& s) {
    const int Nc = s.num_classes, D = s.latent_channels, k = s.latentSize(), K = s.block_size;
    const int spatial = 2 * Nc + 3, C = c.base_channels, Cc = c.cond_channels, T4 = 4 * C;
    temb_dim = C;
    // Condition network K -> K/2 -> K/4.
    const int Ch = std::max(8, Cc / 2);
    cond = register_module("cond", torch::nn::Sequential(conv3(spatial, Ch, 2), norm(Ch), torch::nn::SiLU(),
                                                         conv3(Ch, Cc, 2), norm(Cc), torch::nn::SiLU(),
                                                         conv3(Cc, Cc)));
    cond_fc.conv(spatial, Ch, 3, K / 2);
    cond_fc.conv(Ch, Cc, 3, K / 4);
    cond_fc.conv(Cc, Cc, 3, K / 4);
    tmlp = register_module("tmlp", torch::nn::Sequential(torch::nn::Linear(C, T4), torch::nn::SiLU(),
                                                         torch::nn::Linear(T4, T4)));
    in = register_module("input_conv", conv3(D + Cc + Nc, C));
    fc.conv(D + Cc + Nc, C, 3, k);
    std::vector<int> ch;
    for (int l = 0; l < c.levels; ++l) ch.push_back(C * (l == 0 ? 1 : 2));
    int cur = C, res = k;
    for (int l = 0; l < c.levels; ++l) {
      torch::nn::ModuleList blocks;
      for (int r = 0; r < c.res_blocks; ++r) {
        blocks->push_back(ResBlock(cur, ch[l], T4, res, fc));
        cur = ch[l];
      }
      down_blocks.push_back(register_module("down" + std::to_string(l), blocks));
      skip_ch.push_back(cur);
      if (l + 1 < c.levels) {
        downs.push_back(register_module("downsample" + std::to_string(l), conv3(cur, cur, 2)));
        res /= 2;
        fc.conv(cur, cur, 3, res);
      }
    }
    mid1 = register_module("mid1", ResBlock(cur, cur, T4, res, fc));
    if (c.attention) attn = register_module("attn", Attention(cur, res, fc));
    mid2 = register_module("mid2", ResBlock(cur, cur, T4, res, fc));
    for (int l = c.levels - 1; l >= 0; --l) {
      torch::nn::ModuleList blocks;
      blocks->push_back(ResBlock(cur + skip_ch[l], ch[l], T4, res, fc));
      cur = ch[l];
      for (int r = 0; r < c.res_blocks; ++r) blocks->push_back(ResBlock(cur, cur, T4, res, fc));
      up_blocks.push_back(register_module("up" + std::to_string(l), blocks));
      if (l > 0) {
        ups.push_back(register_module("upsample" + std::to_string(l), conv3(cur, cur)));
        res *= 2;
        fc.conv(cur, cur, 3, res);
      }
    }
    out_norm = register_module("out_norm", norm(cur));
    out = register_module("output_conv", conv3(cur, D));
    fc.conv(cur, D, 3, k);
    torch::NoGradGuard ng;
    out->weight.zero_();  // the untrained model predicts u = 0
    out->bias.zero_();
    latent_scale = register_buffer("latent_scale", torch::zeros({1}));
  }

  torch::Tensor timeEmbedding(const torch::Tensor& t) {
    const int half = temb_dim / 2;
    auto freqs = torch::exp(-std::log(10000.0) * torch::arange(half, t.options().dtype(torch::kFloat32)) / half);
    auto a = t.to(torch::kFloat32).unsqueeze(1) * freqs.unsqueeze(0);
    return tmlp->forward(torch::cat({torch::sin(a), torch::cos(a)}, 1));
  }

  // zt: B D k^3; t: B (long); c: B Cc k^3 (condition features); y: B Nc k^3.
  torch::Tensor forward(const torch::Tensor& zt, const torch::Tensor& t, const torch::Tensor& c,
                        const torch::Tensor& y) {
    auto temb = timeEmbedding(t);
    auto h = in(torch::cat({zt, c, y}, 1));
    std::vector<torch::Tensor> skips;
    for (std::size_t l = 0; l < down_blocks.size(); ++l) {
      for (auto& m : *down_blocks[l]) h = m->as<ResBlock>()->forward(h, temb);
      skips.push_back(h);
      if (l < downs.size()) h = downs[l](h);
    }
    h = mid1(h, temb);
    if (attn) h = attn(h);
    h = mid2(h, temb);
    for (std::size_t u = 0; u < up_blocks.size(); ++u) {
      const std::size_t l = down_blocks.size() - 1 - u;
      h = torch::cat({h, skips[l]}, 1);
      for (auto& m : *up_blocks[u]) h = m->as<ResBlock>()->forward(h, temb);
      if (u < ups.size()) {
        h = torch::nn::functional::interpolate(
            h, torch::nn::functional::InterpolateFuncOptions().scale_factor(std::vector<double>{2, 2, 2}).mode(
                   torch::kNearest));
        h = ups[u](h);
      }
    }
    return out(torch::silu(out_norm(h)));
  }

  int temb_dim = 0;
  FlopCounter fc, cond_fc;
  std::vector<int> skip_ch;
  torch::nn::Sequential cond{nullptr}, tmlp{nullptr};
  torch::nn::Conv3d in{nullptr}, out{nullptr};
  std::vector<torch::nn::ModuleList> down_blocks, up_blocks;
  std::vector<torch::nn::Conv3d> downs, ups;
  ResBlock mid1{nullptr}, mid2{nullptr};
  Attention attn{nullptr};
  torch::nn::GroupNorm out_norm{nullptr};
  torch::Tensor latent_scale;
};
TORCH_MODULE(UNet);

// ᾱ_t for t = 0..T-1 (step t is the (t+1)-th noising step).
std::vector<double> alphaBars(const LdmConfig& c) {
  std::vector<double> ab(c.timesteps);
  const int T = c.timesteps;
  if (c.schedule == "linear") {
    double prod = 1;
    for (int t = 0; t < T; ++t) {
      const double beta = 1e-4 + (0.02 - 1e-4) * t / std::max(1, T - 1);
      prod *= 1 - beta;
      ab[t] = prod;
    }
  } else {  // cosine (Nichol & Dhariwal), β clipped at 0.999
    auto f = [&](double t) { return std::pow(std::cos((t / T + 0.008) / 1.008 * M_PI / 2), 2); };
    double prod = 1;
    for (int t = 0; t < T; ++t) {
      const double beta = std::min(0.999, 1 - f(t + 1) / f(t));
      prod *= 1 - beta;
      ab[t] = prod;
    }
  }
  return ab;
}

}  // namespace

struct LdmModel::Impl {
  LdmConfig cfg;
  LdmShape shape;
  torch::Device device{torch::kCPU};
  mutable UNet net{nullptr};
  mutable UNet ema{nullptr};
  std::unique_ptr<torch::optim::AdamW> opt;
  const DataParallel* dp = nullptr;
  std::uint64_t seed = 0;  // with the step, seeds each training step's draws
  std::vector<double> alpha_bar;
  torch::Tensor alpha_bar_t;  // on device, float
  std::int64_t step = 0;

  // Dense condition channels: spatial B x (2 Nc + 3) x K^3 and y: B x Nc.
  std::pair<torch::Tensor, torch::Tensor> conditionTensors(const std::vector<BlockConditions>& cs) const {
    const int K = shape.block_size, Nc = shape.num_classes;
    const std::int64_t n = static_cast<std::int64_t>(K) * K * K, B = static_cast<std::int64_t>(cs.size());
    auto gen = torch::empty({B, n}, torch::kInt16);
    auto pend = torch::empty({B, n}, torch::kLong);
    auto tgt = torch::empty({B, n}, torch::kUInt8);
    auto y = torch::zeros({B, Nc}, torch::kFloat32);
    for (std::int64_t b = 0; b < B; ++b) {
      const BlockConditions& c = cs[static_cast<std::size_t>(b)];
      if (c.size != K || c.num_classes != Nc || static_cast<std::int64_t>(c.gen.size()) != n ||
          static_cast<std::int64_t>(c.pending.size()) != n || static_cast<std::int64_t>(c.target.size()) != n)
        throw FormatError("LDM conditions: expected K = " + std::to_string(K) + " and " + std::to_string(Nc) +
                          " classes, got K = " + std::to_string(c.size) + " and " + std::to_string(c.num_classes));
      std::memcpy(gen[b].data_ptr(), c.gen.data(), n * sizeof(std::int16_t));
      std::memcpy(pend[b].data_ptr(), c.pending.data(), n * sizeof(std::uint64_t));
      std::memcpy(tgt[b].data_ptr(), c.target.data(), n);
      if (c.target_class >= 0) y[b][c.target_class] = 1.f;
    }
    auto gen_oh = torch::one_hot(gen.to(torch::kLong) + 1, Nc + 2).narrow(2, 1, Nc + 1);  // B n Nc+1
    auto bits = torch::arange(Nc, torch::kLong);
    auto pend_oh = pend.unsqueeze(2).__rshift__(bits).bitwise_and(1);                      // B n Nc
    auto tl = tgt.to(torch::kLong).unsqueeze(2);
    auto tgt_oh = torch::cat({tl.bitwise_and(1), tl.__rshift__(1).bitwise_and(1)}, 2);    // B n 2
    auto spatial = torch::cat({gen_oh, pend_oh, tgt_oh}, 2).to(torch::kFloat32).permute({0, 2, 1}).reshape(
        {B, 2 * Nc + 3, K, K, K});
    return {spatial.to(device), y.to(device)};
  }

  torch::Tensor latents(const std::vector<float>& z0, std::int64_t B) const {
    const int k = shape.latentSize();
    if (static_cast<std::int64_t>(z0.size()) != B * static_cast<std::int64_t>(shape.latentValues()))
      throw FormatError("LDM latents: expected " + std::to_string(B) + " x " + std::to_string(shape.latentValues()) +
                        " values, got " + std::to_string(z0.size()));
    return torch::from_blob(const_cast<float*>(z0.data()), {B, shape.latent_channels, k, k, k}, torch::kFloat32)
        .to(device)
        .clone();
  }

  torch::Tensor broadcastY(const torch::Tensor& y) const {
    const int k = shape.latentSize();
    return y.view({y.size(0), y.size(1), 1, 1, 1}).expand({y.size(0), y.size(1), k, k, k});
  }

  // The velocity loss at given t and ε.
  torch::Tensor loss(UNet& m, const std::vector<BlockConditions>& cs, const std::vector<float>& z0v,
                     const torch::Tensor& t, const torch::Tensor& eps) const {
    const std::int64_t B = static_cast<std::int64_t>(cs.size());
    const float scale = net->latent_scale.item<float>();
    auto z0 = latents(z0v, B) / scale;
    auto [spatial, y] = conditionTensors(cs);
    auto ab = alpha_bar_t.index_select(0, t).view({B, 1, 1, 1, 1});
    auto zt = ab.sqrt() * z0 + (1 - ab).sqrt() * eps;
    auto v = ab.sqrt() * eps - (1 - ab).sqrt() * z0;
    auto pred = m->forward(zt, t, m->cond->forward(spatial), broadcastY(y));
    return torch::mse_loss(pred, v);
  }

  void emaUpdate() {
    torch::NoGradGuard ng;
    const double d = std::min<double>(cfg.ema_decay, (1.0 + step) / (10.0 + step));
    auto src = net->parameters();
    auto dst = ema->parameters();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i].mul_(d).add_(src[i], 1 - d);
  }
};

LdmModel::LdmModel(const LdmConfig& cfg, const LdmShape& shape, Device device, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  cfg.validate("ldm");
  if (shape.block_size < 4 || shape.block_size % 4 != 0)
    throw ConfigError("ldm: block size " + std::to_string(shape.block_size) + " must be a positive multiple of 4");
  const int k = shape.latentSize();
  if (k % (1 << (cfg.levels - 1)) != 0)
    throw ConfigError("ldm.levels: " + std::to_string(cfg.levels) + " levels need a latent size divisible by " +
                      std::to_string(1 << (cfg.levels - 1)) + ", the latent is " + std::to_string(k) + "^3");
  if (shape.num_classes < 1 || shape.num_classes > 64)
    throw ConfigError("ldm: " + std::to_string(shape.num_classes) + " object classes (supported: 1 to 64)");
  impl_->device = torchDevice(device);
  impl_->cfg = cfg;
  impl_->shape = shape;
  impl_->seed = seed;
  torch::manual_seed(seed);
  impl_->net = UNet(cfg, shape);
  impl_->ema = UNet(cfg, shape);
  {
    torch::NoGradGuard ng;
    auto src = impl_->net->parameters();
    auto dst = impl_->ema->parameters();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  }
  impl_->net->to(impl_->device);
  impl_->ema->to(impl_->device);
  impl_->opt = std::make_unique<torch::optim::AdamW>(
      impl_->net->parameters(), torch::optim::AdamWOptions(cfg.learning_rate).weight_decay(cfg.weight_decay));
  impl_->alpha_bar = alphaBars(cfg);
  std::vector<float> abf(impl_->alpha_bar.begin(), impl_->alpha_bar.end());
  impl_->alpha_bar_t = torch::tensor(abf, torch::kFloat32).to(impl_->device);
}

LdmModel::~LdmModel() = default;
LdmModel::LdmModel(LdmModel&&) noexcept = default;
LdmModel& LdmModel::operator=(LdmModel&&) noexcept = default;

const LdmConfig& LdmModel::config() const { return impl_->cfg; }
const LdmShape& LdmModel::shape() const { return impl_->shape; }
std::int64_t LdmModel::step() const { return impl_->step; }
double LdmModel::unetFlops() const { return impl_->net->fc.flops; }
double LdmModel::conditionFlops() const { return impl_->net->cond_fc.flops; }

std::int64_t LdmModel::parameterCount() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

float LdmModel::latentScale() const { return impl_->net->latent_scale.item<float>(); }
void LdmModel::setLatentScale(float scale) {
  if (!(scale > 0.f) || !std::isfinite(scale)) throw FormatError("LDM latent scale must be positive and finite");
  torch::NoGradGuard ng;
  impl_->net->latent_scale.fill_(scale);
  impl_->ema->latent_scale.fill_(scale);
}

LdmStats LdmModel::trainStep(const std::vector<BlockConditions>& conditions, const std::vector<float>& z0) {
  Impl& m = *impl_;
  if (m.net->latent_scale.item<float>() <= 0.f) throw Error("LDM: the latent scale is not set");
  m.net->train();
  const std::int64_t B = static_cast<std::int64_t>(conditions.size());
  // Timesteps and noise from a generator of (seed, step), so a resumed run draws what
  // the uninterrupted one would; drawn for the group's N·B samples and this rank's rows
  // taken, so N ranks draw what one process of batch N·B does.
  const std::int64_t N = m.dp ? m.dp->worldSize() : 1, r = m.dp ? m.dp->rank() : 0;
  auto gen = at::make_generator<at::CPUGeneratorImpl>(mixSeed(m.seed, static_cast<std::uint64_t>(m.step)));
  auto t = torch::randint(m.cfg.timesteps, {N * B}, gen, torch::kLong).slice(0, r * B, (r + 1) * B).to(m.device);
  auto eps = torch::randn({N * B, m.shape.latent_channels, m.shape.latentSize(), m.shape.latentSize(),
                           m.shape.latentSize()},
                          gen, torch::kFloat32)
                 .slice(0, r * B, (r + 1) * B)
                 .to(m.device);
  auto loss = m.loss(m.net, conditions, z0, t, eps);
  m.opt->zero_grad();
  loss.backward();
  detail::averageGradients(m.dp, m.net->parameters());
  m.opt->step();
  ++m.step;
  m.emaUpdate();
  return LdmStats{detail::meanOverRanks(m.dp, loss.detach().to(torch::kCPU), "the loss all-reduce").item<double>()};
}

void LdmModel::setDataParallel(const DataParallel* dp) { impl_->dp = dp; }

LdmStats LdmModel::evaluate(const std::vector<BlockConditions>& conditions, const std::vector<float>& z0,
                            std::uint64_t seed) const {
  torch::NoGradGuard ng;
  Impl& m = *impl_;
  m.ema->eval();
  const std::int64_t B = static_cast<std::int64_t>(conditions.size());
  auto gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  auto t = torch::randint(m.cfg.timesteps, {B}, gen, torch::kLong).to(m.device);
  const int k = m.shape.latentSize();
  auto eps = torch::randn({B, m.shape.latent_channels, k, k, k}, gen, torch::kFloat32).to(m.device);
  return LdmStats{m.loss(m.ema, conditions, z0, t, eps).item<double>()};
}

std::vector<float> LdmModel::sample(const std::vector<BlockConditions>& conditions,
                                    const std::vector<std::uint64_t>& seeds, Sampler sampler, int steps) const {
  torch::NoGradGuard ng;
  const Impl& m = *impl_;
  const int T = m.cfg.timesteps;
  if (sampler == Sampler::kDdim && (steps < 1 || steps > T))
    throw ConfigError("DDIM steps " + std::to_string(steps) + " must be in [1, " + std::to_string(T) + "]");
  const float scale = m.net->latent_scale.item<float>();
  if (scale <= 0.f) throw Error("LDM: the model is untrained (no latent scale)");
  UNet& net = m.ema;
  net->eval();
  const std::int64_t B = static_cast<std::int64_t>(conditions.size());
  const int k = m.shape.latentSize();
  VOX_CHECK_EQ(seeds.size(), conditions.size());  // one seed per condition
  std::vector<at::Generator> gens;
  for (std::uint64_t s : seeds) gens.push_back(at::make_generator<at::CPUGeneratorImpl>(s));
  auto noise = [&] {
    std::vector<torch::Tensor> parts;
    for (auto& g : gens) parts.push_back(torch::randn({1, m.shape.latent_channels, k, k, k}, g, torch::kFloat32));
    return torch::cat(parts, 0).to(m.device);
  };
  auto [spatial, y] = m.conditionTensors(conditions);
  const auto c = net->cond->forward(spatial);  // once per sample, not per step
  const auto yb = m.broadcastY(y);
  auto z = noise();
  auto predict = [&](int t) {
    auto tt = torch::full({B}, t, torch::TensorOptions().dtype(torch::kLong).device(m.device));
    return net->forward(z, tt, c, yb);
  };
  const auto& ab = m.alpha_bar;
  if (sampler == Sampler::kDdim) {
    std::vector<int> ts;
    for (int i = 0; i < steps; ++i) {
      const int t = static_cast<int>(std::llround((T - 1) * (1.0 - static_cast<double>(i) / steps)));
      if (ts.empty() || t != ts.back()) ts.push_back(t);
    }
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const int t = ts[i];
      const double a = ab[t], a_prev = i + 1 < ts.size() ? ab[ts[i + 1]] : 1.0;
      auto v = predict(t);
      auto z0 = std::sqrt(a) * z - std::sqrt(1 - a) * v;
      auto eps = std::sqrt(1 - a) * z + std::sqrt(a) * v;
      z = std::sqrt(a_prev) * z0 + std::sqrt(1 - a_prev) * eps;
    }
  } else {
    for (int t = T - 1; t >= 0; --t) {
      const double a = ab[t], a_prev = t > 0 ? ab[t - 1] : 1.0;
      const double beta = 1 - a / a_prev;
      auto v = predict(t);
      auto z0 = std::sqrt(a) * z - std::sqrt(1 - a) * v;
      // Posterior q(z_{t-1} | z_t, z_0).
      const double c0 = std::sqrt(a_prev) * beta / (1 - a), ct = std::sqrt(1 - beta) * (1 - a_prev) / (1 - a);
      z = c0 * z0 + ct * z;
      if (t > 0) z = z + std::sqrt(beta * (1 - a_prev) / (1 - a)) * noise();
    }
  }
  auto out = (z * scale).to(torch::kCPU).contiguous();
  return std::vector<float>(out.data_ptr<float>(), out.data_ptr<float>() + out.numel());
}

void LdmModel::save(const std::filesystem::path& file, const std::string& extra_json) const {
  torch::serialize::OutputArchive ar, ema_ar;
  impl_->net->save(ar);
  impl_->ema->save(ema_ar);
  ar.write("ema", ema_ar);
  detail::writeWeightsDigest(ar, detail::weightsDigest({impl_->net.get(), impl_->ema.get()}, false));
  detail::saveTrainingState(ar, *impl_->opt, impl_->step, extra_json, file);
}

void LdmModel::saveWeights(const std::filesystem::path& file, const std::string& extra_json) const {
  torch::serialize::OutputArchive ar;
  detail::writeWeights(ar, *impl_->ema);
  detail::writeWeightsDigest(ar, detail::weightsDigest({impl_->ema.get()}, true));
  detail::saveWeightsOnly(ar, impl_->step, extra_json, file);
}

std::string LdmModel::load(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw IoError(file.string() + ": no such checkpoint");
  try {
    torch::serialize::InputArchive ar;
    ar.load_from(file.string(), impl_->device);
    if (detail::isWeightsOnly(ar)) {
      // The EMA weights only: both copies start from them.
      detail::readWeights(ar, *impl_->ema, file);
      detail::checkWeightsDigest(ar, {impl_->ema.get()}, true, file);
      detail::readWeights(ar, *impl_->net, file);
      return detail::loadTrainingState(ar, *impl_->opt, impl_->step);
    }
    detail::loadModuleChecked(*impl_->net, ar, file);
    torch::serialize::InputArchive ema_ar;
    ar.read("ema", ema_ar);
    detail::loadModuleChecked(*impl_->ema, ema_ar, file);
    detail::checkWeightsDigest(ar, {impl_->net.get(), impl_->ema.get()}, false, file);
    return detail::loadTrainingState(ar, *impl_->opt, impl_->step);
  } catch (const c10::Error& e) {
    throw FormatError(file.string() + ": not an LDM checkpoint of this shape (" +
                      std::string(e.what_without_backtrace()) + ")");
  }
}

std::string LdmModel::readCheckpointExtra(const std::filesystem::path& file) {
  return detail::readCheckpointExtraJson(file, "LDM");
}

}  // namespace voxscene
