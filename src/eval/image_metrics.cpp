#include "voxscene/eval/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

// Narrow torch headers (not <torch/torch.h>): the parse is most of a torch TU's build.
// script.h first: linalg.h expects torch::Tensor declared.
// clang-format off
#include <torch/script.h>
#include <torch/cuda.h>
#include <torch/linalg.h>
#include <torch/utils.h>
// clang-format on

#include "voxscene/error.h"
#include "voxscene/util/progress.h"
#include "voxscene/util/random.h"
#include "util/torch_device.h"

namespace voxscene {

namespace {

// ---- PIL's bicubic resampling (libImaging/Resample.c), float images ----

// PIL's cubic with a = -0.5 (support 2).
double bicubicPil(double x) {
  constexpr double a = -0.5;
  x = std::abs(x);
  if (x < 1.0) return ((a + 2.0) * x - (a + 3.0)) * x * x + 1.0;
  if (x < 2.0) return (((x - 5.0) * x + 8.0) * x - 4.0) * a;
  return 0.0;
}

// For each output sample: the first input sample and normalised weights, as PIL's
// precompute_coeffs (support widened by the scale when shrinking = antialiasing;
// taps outside the image dropped and the rest renormalised).
struct Taps {
  int first = 0;
  std::vector<double> w;
};
std::vector<Taps> pilTaps(int in_size, int out_size) {
  const double scale = static_cast<double>(in_size) / out_size;
  const double filterscale = std::max(scale, 1.0);
  const double support = 2.0 * filterscale;
  std::vector<Taps> taps(out_size);
  for (int o = 0; o < out_size; ++o) {
    const double center = (o + 0.5) * scale;
    // PIL rounds with a C cast (truncation towards zero), then clamps.
    const int lo = std::max(static_cast<int>(center - support + 0.5), 0);
    const int hi = std::min(static_cast<int>(center + support + 0.5), in_size);
    Taps& t = taps[o];
    t.first = lo;
    double sum = 0;
    for (int i = lo; i < hi; ++i) {
      t.w.push_back(bicubicPil((i - center + 0.5) / filterscale));
      sum += t.w.back();
    }
    if (sum != 0.0)
      for (double& w : t.w) w /= sum;
  }
  return taps;
}

// One channel [h][w] -> [h][out_w] (PIL's horizontal pass; float storage as mode "F").
std::vector<float> resampleRows(const std::vector<float>& in, int w, int h, int out_w) {
  if (out_w == w) return in;
  const std::vector<Taps> taps = pilTaps(w, out_w);
  std::vector<float> out(static_cast<std::size_t>(h) * out_w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < out_w; ++x) {
      const Taps& t = taps[x];
      double s = 0;
      for (std::size_t k = 0; k < t.w.size(); ++k) s += in[static_cast<std::size_t>(y) * w + t.first + k] * t.w[k];
      out[static_cast<std::size_t>(y) * out_w + x] = static_cast<float>(s);
    }
  return out;
}

// One channel [h][w] -> [out_h][w] (PIL's vertical pass).
std::vector<float> resampleColumns(const std::vector<float>& in, int w, int h, int out_h) {
  if (out_h == h) return in;
  const std::vector<Taps> taps = pilTaps(h, out_h);
  std::vector<float> out(static_cast<std::size_t>(out_h) * w);
  for (int y = 0; y < out_h; ++y) {
    const Taps& t = taps[y];
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (std::size_t k = 0; k < t.w.size(); ++k) s += in[(t.first + k) * w + x] * t.w[k];
      out[static_cast<std::size_t>(y) * w + x] = static_cast<float>(s);
    }
  }
  return out;
}

// ---- feature sets as double tensors ----

torch::Tensor toTensor(const FeatureRows& rows, const char* name) {
  if (rows.empty()) throw ConfigError(std::string("features of set ") + name + ": no rows");
  const std::size_t d = rows[0].size();
  if (d == 0) throw ConfigError(std::string("features of set ") + name + ": rows are empty");
  torch::Tensor t = torch::empty({static_cast<long>(rows.size()), static_cast<long>(d)}, torch::kDouble);
  double* p = t.data_ptr<double>();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != d)
      throw ConfigError(std::string("features of set ") + name + ": row " + std::to_string(i) + " has " +
                        std::to_string(rows[i].size()) + " values, row 0 has " + std::to_string(d));
    for (std::size_t j = 0; j < d; ++j) {
      if (!std::isfinite(rows[i][j]))
        throw FormatError(std::string("features of set ") + name + ": row " + std::to_string(i) +
                          " has a non-finite value");
      p[i * d + j] = rows[i][j];
    }
  }
  return t;
}

void checkSameDim(const torch::Tensor& a, const torch::Tensor& b) {
  if (a.size(1) != b.size(1))
    throw ConfigError("feature sets differ in dimension: " + std::to_string(a.size(1)) + " vs " +
                      std::to_string(b.size(1)) + " (features from different networks?)");
}

// Unbiased covariance [D, D] of rows [N, D].
torch::Tensor covariance(const torch::Tensor& x) {
  const torch::Tensor c = x - x.mean(0, /*keepdim=*/true);
  return c.t().matmul(c) / static_cast<double>(x.size(0) - 1);
}

// Symmetric PSD square root via eigh; tiny negative eigenvalues (rounding) become 0.
// Eigenvalues of a PSD matrix with those below its rounding noise set to 0: with fewer
// images than feature dimensions the covariances are rank-deficient, and the square
// root of an eigenvalue that should be 0 but came out as eps * λ_max is sqrt(eps *
// λ_max): tens of FID units on pixel-scale features, varying with the LAPACK thread
// count.
torch::Tensor cleanEigenvalues(const torch::Tensor& values) {
  const double noise = 1e-10 * std::max(0.0, values.max().item<double>());
  return torch::where(values > noise, values, torch::zeros_like(values));
}

torch::Tensor sqrtPsd(const torch::Tensor& s) {
  auto [values, vectors] = torch::linalg::eigh(s, "L");
  return (vectors * cleanEigenvalues(values).sqrt().unsqueeze(0)).matmul(vectors.t());
}

// m distinct indices out of [0, n): the first m of a partial Fisher–Yates shuffle.
torch::Tensor sampleWithoutReplacement(Rng& rng, long n, long m) {
  std::vector<long> idx(n);
  for (long i = 0; i < n; ++i) idx[i] = i;
  for (long i = 0; i < m; ++i) std::swap(idx[i], idx[i + uniformBelow(rng, n - i)]);
  idx.resize(m);
  return torch::tensor(idx, torch::kLong);
}

std::string c10Message(const c10::Error& e) { return e.what_without_backtrace(); }

}  // namespace

// ---- resize ----

std::vector<float> resizeBicubicPil(const Image& img, int width, int height) {
  if (img.width <= 0 || img.height <= 0) throw ConfigError("resize: empty image");
  if (width <= 0 || height <= 0)
    throw ConfigError("resize: target size " + std::to_string(width) + "x" + std::to_string(height));
  const std::size_t in_px = static_cast<std::size_t>(img.width) * img.height;
  const std::size_t out_px = static_cast<std::size_t>(width) * height;
  std::vector<float> out(3 * out_px);
  for (int c = 0; c < 3; ++c) {
    std::vector<float> plane(in_px);
    for (std::size_t i = 0; i < in_px; ++i) plane[i] = img.rgb[i * 3 + c];
    // PIL resamples horizontally first, then vertically.
    plane = resampleColumns(resampleRows(plane, img.width, img.height, width), width, img.height, height);
    // clean-fid clips after the float resize (bicubic overshoots at edges).
    for (std::size_t i = 0; i < out_px; ++i) out[c * out_px + i] = std::clamp(plane[i], 0.f, 255.f);
  }
  return out;
}

// ---- the network ----

struct InceptionFeatures::Impl {
  std::filesystem::path file;
  torch::jit::Module module;
  torch::Device device{torch::kCPU};
  bool pass_return_features = false;
};

InceptionFeatures::InceptionFeatures(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
InceptionFeatures::InceptionFeatures(InceptionFeatures&&) noexcept = default;
InceptionFeatures& InceptionFeatures::operator=(InceptionFeatures&&) noexcept = default;
InceptionFeatures::~InceptionFeatures() = default;

const std::filesystem::path& InceptionFeatures::file() const { return impl_->file; }

InceptionFeatures InceptionFeatures::load(const std::filesystem::path& file, Device device) {
  auto impl = std::make_unique<Impl>();
  impl->file = file;
  impl->device = torchDevice(device);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw IoError(file.string() + ": cannot read the feature network: no such file");
  try {
    impl->module = torch::jit::load(file.string(), impl->device);
  } catch (const c10::Error& e) {
    throw FormatError(file.string() + ": not a TorchScript module: " + c10Message(e));
  } catch (const std::exception& e) {
    throw FormatError(file.string() + ": not a TorchScript module: " + e.what());
  }
  impl->module.eval();
  const auto forward = impl->module.find_method("forward");
  if (!forward) throw FormatError(file.string() + ": the TorchScript module has no forward method");
  // clean-fid's inception-2015-12-05.pt returns logits unless return_features=True.
  for (const c10::Argument& arg : forward->function().getSchema().arguments())
    if (arg.name() == "return_features" && arg.type()->kind() == c10::TypeKind::BoolType)
      impl->pass_return_features = true;
  return InceptionFeatures(std::move(impl));
}

FeatureRows InceptionFeatures::features(const std::vector<std::filesystem::path>& pngs, int batch) const {
  if (batch < 1) throw ConfigError("inception batch must be at least 1, got " + std::to_string(batch));
  const std::string where = impl_->file.string();
  constexpr int S = kInputSize;
  constexpr std::size_t image_floats = 3 * static_cast<std::size_t>(S) * S;
  torch::NoGradGuard no_grad;
  FeatureRows rows;
  rows.reserve(pngs.size());
  Progress progress("inception features", pngs.size());
  for (std::size_t begin = 0; begin < pngs.size(); begin += batch) {
    const std::size_t n = std::min<std::size_t>(batch, pngs.size() - begin);
    // [n, 3, 299, 299] float32, 0..255, as clean-fid feeds its network.
    torch::Tensor x = torch::empty({static_cast<long>(n), 3, S, S}, torch::kFloat);
    for (std::size_t i = 0; i < n; ++i) {
      const std::vector<float> px = resizeBicubicPil(readImage(pngs[begin + i]), S, S);
      std::copy(px.begin(), px.end(), x.data_ptr<float>() + i * image_floats);
    }
    c10::IValue out;
    try {
      torch::jit::Kwargs kwargs;
      if (impl_->pass_return_features) kwargs.emplace("return_features", true);
      out = impl_->module.get_method("forward")({x.to(impl_->device)}, kwargs);
    } catch (const c10::Error& e) {
      throw FormatError(where + ": forward failed on the batch from " + pngs[begin].string() + ": " + c10Message(e));
    } catch (const std::exception& e) {
      throw FormatError(where + ": forward failed on the batch from " + pngs[begin].string() + ": " + e.what());
    }
    if (!out.isTensor())
      throw FormatError(where + ": forward returned " + out.tagKind() + ", expected a [N, D] tensor");
    const torch::Tensor f = out.toTensor().to(torch::kCPU, torch::kFloat).contiguous();
    if (f.dim() != 2 || f.size(0) != static_cast<long>(n) || f.size(1) < 1)
      throw FormatError(where + ": forward returned a tensor of shape " + c10::str(f.sizes()) + " for " +
                        std::to_string(n) + " images, expected [" + std::to_string(n) +
                        ", D] (flatten the pool features in the exported module)");
    const long d = f.size(1);
    if (!rows.empty() && static_cast<long>(rows[0].size()) != d)
      throw FormatError(where + ": forward returned " + std::to_string(d) + " features, earlier batches " +
                        std::to_string(rows[0].size()));
    const float* p = f.data_ptr<float>();
    for (std::size_t i = 0; i < n; ++i) rows.emplace_back(p + i * d, p + (i + 1) * d);
    progress.step(n);
  }
  progress.done();
  return rows;
}

// ---- metrics ----

double frechetDistance(const FeatureRows& a, const FeatureRows& b) {
  if (a.size() < 2 || b.size() < 2)
    throw ConfigError("FID needs at least 2 images a set, got " + std::to_string(a.size()) + " and " +
                      std::to_string(b.size()));
  const torch::Tensor xa = toTensor(a, "a"), xb = toTensor(b, "b");
  checkSameDim(xa, xb);
  const torch::Tensor dmu = xa.mean(0) - xb.mean(0);
  const torch::Tensor sa = covariance(xa), sb = covariance(xb);
  // Tr (Sa Sb)^½ = Σ √eig(Sa^½ Sb Sa^½): same spectrum as Sa Sb, but symmetric PSD, so
  // eigh applies and no complex parts appear (scipy's sqrtm may give them).
  const torch::Tensor ra = sqrtPsd(sa);
  torch::Tensor m = ra.matmul(sb).matmul(ra);
  m = 0.5 * (m + m.t());
  const double tr_sqrt = cleanEigenvalues(torch::linalg::eigvalsh(m, "L")).sqrt().sum().item<double>();
  return dmu.dot(dmu).item<double>() + sa.trace().item<double>() + sb.trace().item<double>() - 2.0 * tr_sqrt;
}

double kernelInceptionDistance(const FeatureRows& a, const FeatureRows& b, int subsets, int subset_size,
                               std::uint64_t seed) {
  if (subsets < 1) throw ConfigError("KID subsets must be at least 1, got " + std::to_string(subsets));
  const long m =
      std::min<long>({static_cast<long>(subset_size), static_cast<long>(a.size()), static_cast<long>(b.size())});
  if (m < 2)
    throw ConfigError("KID needs subsets of at least 2 images, got min(subset size " + std::to_string(subset_size) +
                      ", " + std::to_string(a.size()) + ", " + std::to_string(b.size()) + ")");
  const torch::Tensor xa = toTensor(a, "a"), xb = toTensor(b, "b");
  checkSameDim(xa, xb);
  const double d = static_cast<double>(xa.size(1));
  auto kernel = [d](const torch::Tensor& x, const torch::Tensor& y) { return (x.matmul(y.t()) / d + 1.0).pow(3); };
  // Subsets that are the whole of both sets are all the same (sums do not depend on
  // order): one suffices.
  const int runs = (m == xa.size(0) && m == xb.size(0)) ? 1 : subsets;
  Rng rng(seed);
  double total = 0;
  for (int s = 0; s < runs; ++s) {
    // clean-fid's order: x from b, then y from a.
    const torch::Tensor x = xb.index_select(0, sampleWithoutReplacement(rng, xb.size(0), m));
    const torch::Tensor y = xa.index_select(0, sampleWithoutReplacement(rng, xa.size(0), m));
    const torch::Tensor kxx = kernel(x, x), kyy = kernel(y, y);
    const double same = (kxx.sum() - kxx.trace() + kyy.sum() - kyy.trace()).item<double>();
    const double cross = kernel(x, y).sum().item<double>();
    total += same / (m * (m - 1.0)) - 2.0 * cross / (static_cast<double>(m) * m);
  }
  return total / runs;
}

double categoryKl(const std::map<std::string, double>& p_counts, const std::map<std::string, double>& q_counts) {
  constexpr double eps = 1e-6;  // ATISS / DiffuScene categorical_kl
  auto total = [](const std::map<std::string, double>& counts, const char* name) {
    double t = 0;
    for (const auto& [cls, n] : counts) {
      if (!(n >= 0) || !std::isfinite(n))
        throw ConfigError(std::string("category KL: ") + name + " count of '" + cls + "' is " + std::to_string(n));
      t += n;
    }
    if (!(t > 0)) throw ConfigError(std::string("category KL: the ") + name + " counts are all zero");
    return t;
  };
  const double tp = total(p_counts, "ground-truth"), tq = total(q_counts, "generated");
  std::set<std::string> classes;
  for (const auto& kv : p_counts) classes.insert(kv.first);
  for (const auto& kv : q_counts) classes.insert(kv.first);
  auto freq = [](const std::map<std::string, double>& counts, const std::string& cls, double t) {
    const auto it = counts.find(cls);
    return it == counts.end() ? 0.0 : it->second / t;
  };
  double kl = 0;
  for (const std::string& cls : classes) {
    const double p = freq(p_counts, cls, tp), q = freq(q_counts, cls, tq);
    kl += p * (std::log(p + eps) - std::log(q + eps));
  }
  return kl;
}

}  // namespace voxscene
