// Statistical image metrics: the PIL bicubic resize against PIL's own numbers, FID on
// sample sets with exact sample covariances, KID against hand sums, the category KL,
// and the TorchScript feature path on a tiny network written here.
// Torch only to build stand-in networks (the library API has no torch types). It comes
// first: its glog brings a CHECK macro that must not replace Catch2's.
// clang-format off
#include <torch/cuda.h>
#include <torch/script.h>
#undef CHECK
#include <catch2/catch.hpp>
// clang-format on

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/eval/distribution_metrics.h"
#include "voxscene/eval/image_metrics.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/render/image.h"

namespace fs = std::filesystem;
using namespace voxscene;

namespace {

// Four 2-D points with sample mean 0 and unbiased sample covariance exactly I.
FeatureRows whiteSquare() {
  const float s = std::sqrt(0.75f);
  return {{s, s}, {s, -s}, {-s, s}, {-s, -s}};
}

// Rows of `z` mapped by x -> L x + mu: sample mean mu, sample covariance L Lᵀ (exact
// up to float rounding).
FeatureRows affine(const FeatureRows& z, const std::vector<std::vector<float>>& L, const std::vector<float>& mu) {
  FeatureRows out;
  for (const auto& r : z) {
    std::vector<float> o(mu);
    for (std::size_t i = 0; i < L.size(); ++i)
      for (std::size_t j = 0; j < r.size(); ++j) o[i] += L[i][j] * r[j];
    out.push_back(o);
  }
  return out;
}

FeatureRows gaussianRows(int n, int d, double mean, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(mean, sigma);
  FeatureRows rows(n, std::vector<float>(d));
  for (auto& r : rows)
    for (float& v : r) v = static_cast<float>(g(rng));
  return rows;
}

Image solid(int w, int h, Rgb8 c) { return Image(w, h, c); }

// Left half `l`, right half `r`.
Image halves(int w, int h, Rgb8 l, Rgb8 r) {
  Image img(w, h, l);
  for (int y = 0; y < h; ++y)
    for (int x = w / 2; x < w; ++x) img.set(x, y, r);
  return img;
}

// Stand-in feature networks, saved as TorchScript.
// D = 6: per-channel mean and mean of squares, only when return_features (else D = 3),
// as clean-fid's Inception returns logits unless asked for features.
void saveTiny(const fs::path& file) {
  torch::jit::Module m("Tiny");
  m.define(R"(
def forward(self, x, return_features: bool = False):
    mean = x.mean([2, 3])
    if return_features:
        return torch.cat([mean, (x * x).mean([2, 3])], 1)
    return mean
)");
  m.save(file.string());
}

void saveModule(const fs::path& file, const std::string& source) {
  torch::jit::Module m("Stand");
  m.define(source);
  m.save(file.string());
}

}  // namespace

TEST_CASE("image metrics: resize is PIL's bicubic", "[image_metrics]") {
  SECTION("shrinking 4 -> 2 by hand") {
    // Scale 2: taps at (i - centre + 0.5) / 2 for i = 0..3, centre 1 => |t| = 0.25, 0.25,
    // 0.75, 1.25; cubic a = -0.5: 0.8671875, 0.8671875, 0.2265625, -0.0703125 (sum 1.890625).
    Image img(4, 1);
    img.set(2, 0, Rgb8(255, 0, 0));
    img.set(3, 0, Rgb8(255, 0, 0));
    const std::vector<float> out = resizeBicubicPil(img, 2, 1);
    REQUIRE(out.size() == 6);
    CHECK(out[0] == Approx((0.2265625 - 0.0703125) * 255 / 1.890625));  // 21.07438 (PIL)
    CHECK(out[1] == Approx(255 - (0.2265625 - 0.0703125) * 255 / 1.890625));
    CHECK(out[2] == 0.f);  // green plane
    CHECK(out[5] == 0.f);  // blue plane
  }
  SECTION("growing 3x3 -> 5x5 against PIL 9.4 (mode F), clipped to [0, 255]") {
    Image img(3, 3);
    const int v[3][3] = {{0, 255, 0}, {255, 0, 255}, {0, 255, 0}};
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) img.set(x, y, Rgb8(v[y][x], 255 - v[y][x], 7));
    const std::vector<float> out = resizeBicubicPil(img, 5, 5);
    const float pil[5][5] = {{0, 96.83681f, 255, 96.83681f, 0},
                             {96.8368f, 121.93305f, 154.14178f, 121.93305f, 96.8368f},
                             {255, 154.14178f, 0, 154.14178f, 255},
                             {96.8368f, 121.93305f, 154.14178f, 121.93305f, 96.8368f},
                             {0, 96.83681f, 255, 96.83681f, 0}};
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x) {
        CHECK(out[y * 5 + x] == Approx(pil[y][x]).margin(1e-3));
        CHECK(out[25 + y * 5 + x] == Approx(255 - pil[y][x]).margin(1e-3));  // green = 255 - red
        CHECK(out[50 + y * 5 + x] == Approx(7).margin(1e-4));                // constant stays
      }
  }
  SECTION("shrinking 5x5 -> 3x3 against PIL 9.4 (antialiased support)") {
    Image img(5, 5);
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x) img.set(x, y, Rgb8((x * 37 + y * 91) % 256, 0, 0));
    const std::vector<float> out = resizeBicubicPil(img, 3, 3);
    const float pil[9] = {53.16923f,  114.07692f, 174.98462f, 146.09053f, 84.37893f,
                          115.47829f, 81.01539f,  147.49188f, 115.336334f};
    for (int i = 0; i < 9; ++i) CHECK(out[i] == Approx(pil[i]).margin(1e-3));
  }
  SECTION("same size is the identity; a constant image stays constant") {
    const Image img = halves(6, 4, Rgb8(10, 20, 30), Rgb8(200, 100, 0));
    const std::vector<float> same = resizeBicubicPil(img, 6, 4);
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 6; ++x)
        for (int c = 0; c < 3; ++c) CHECK(same[c * 24 + y * 6 + x] == img.at(x, y)[c]);
    const std::vector<float> big = resizeBicubicPil(solid(7, 5, Rgb8(9, 99, 250)), 299, 299);
    for (std::size_t i = 0; i < big.size(); i += 997)
      CHECK(big[i] == Approx(i < 299 * 299 ? 9 : i < 2 * 299 * 299 ? 99 : 250));
  }
  CHECK_THROWS_AS(resizeBicubicPil(Image(), 3, 3), ConfigError);
}

TEST_CASE("image metrics: FID against closed forms", "[image_metrics]") {
  const FeatureRows z = whiteSquare();
  SECTION("a set against itself is 0") {
    const FeatureRows g = gaussianRows(50, 5, 1.0, 2.0, 7);
    CHECK(std::abs(frechetDistance(g, g)) < 1e-9);
    CHECK(std::abs(frechetDistance(z, z)) < 1e-12);
  }
  SECTION("a shift only: |dmu|^2") {
    const FeatureRows g = gaussianRows(40, 3, 0.0, 1.0, 11);
    FeatureRows h = g;
    for (auto& r : h) r[0] += 3.f, r[2] -= 4.f;
    CHECK(frechetDistance(g, h) == Approx(25.0).epsilon(1e-5));
  }
  SECTION("diagonal covariances: |dmu|^2 + sum (sigma_a - sigma_b)^2") {
    const FeatureRows a = affine(z, {{2, 0}, {0, 1}}, {1, 0});  // sigma (2, 1), mu (1, 0)
    const FeatureRows b = affine(z, {{1, 0}, {0, 3}}, {0, 2});  // sigma (1, 3), mu (0, 2)
    CHECK(frechetDistance(a, b) == Approx(1 + 4 + 1 + 4).epsilon(1e-5));
  }
  SECTION("non-commuting covariances: 2x2 closed form") {
    // Sa = diag(4, 1), Sb = L Lᵀ = [[1, 1], [1, 2]] (L = [[1, 0], [1, 1]]).
    // For 2x2, Tr sqrt(M) = sqrt(Tr M + 2 sqrt(det M)); Tr(Sa Sb) = 6, det = 4 · 1,
    // so FID = 0 + 5 + 3 - 2 sqrt(10). An element-wise sqrt would give 8 - 2 (2 + sqrt 2).
    const FeatureRows a = affine(z, {{2, 0}, {0, 1}}, {0, 0});
    const FeatureRows b = affine(z, {{1, 0}, {1, 1}}, {0, 0});
    CHECK(frechetDistance(a, b) == Approx(8 - 2 * std::sqrt(10.0)).epsilon(1e-5));
  }
  SECTION("1-D Gaussian samples: (mu_a - mu_b)^2 + (sigma_a - sigma_b)^2") {
    const FeatureRows a = gaussianRows(20000, 1, 0.0, 1.0, 1), b = gaussianRows(20000, 1, 1.0, 2.0, 2);
    CHECK(frechetDistance(a, b) == Approx(2.0).margin(0.1));
  }
  SECTION("bad input") {
    CHECK_THROWS_AS(frechetDistance({{1.f, 2.f}}, z), ConfigError);
    CHECK_THROWS_AS(frechetDistance(z, {{1.f}, {2.f}}), ConfigError);
    CHECK_THROWS_AS(frechetDistance(z, {{1.f, 2.f}, {3.f}}), ConfigError);
    CHECK_THROWS_AS(frechetDistance(z, {{1.f, NAN}, {3.f, 4.f}}), FormatError);
  }
}

TEST_CASE("image metrics: KID", "[image_metrics]") {
  SECTION("a hand sum: 1-D, k(x, y) = (x y + 1)^3") {
    // x (from b) = {2, 3}, y (from a) = {0, 1}: off-diagonal k(2,3) = 343 twice, k(0,1) = 1
    // twice -> 688 / (2 · 1) = 344; cross 1 + 27 + 1 + 64 = 93 -> 2 · 93 / 4 = 46.5.
    CHECK(kernelInceptionDistance({{0.f}, {1.f}}, {{2.f}, {3.f}}, 10) == Approx(344 - 46.5));
  }
  SECTION("a set against itself: 2 (mean off-diagonal k - mean diagonal k) / N") {
    const FeatureRows a = {{0.f}, {1.f}, {2.f}};
    // k: diagonal 1, 8, 125; off-diagonal pairs (0,1) 1, (0,2) 1, (1,2) 27.
    const double off = 2 * (1 + 1 + 27) / 6.0, diag = (1 + 8 + 125) / 3.0;
    CHECK(kernelInceptionDistance(a, a) == Approx(2 * (off - diag) / 3));
  }
  SECTION("same distribution about 0, a shifted one clearly larger") {
    const FeatureRows a = gaussianRows(300, 8, 0.0, 1.0, 3), b = gaussianRows(300, 8, 0.0, 1.0, 4);
    const FeatureRows c = gaussianRows(300, 8, 1.0, 1.0, 5);
    const double same = kernelInceptionDistance(a, b, 20, 100);
    const double shifted = kernelInceptionDistance(a, c, 20, 100);
    CHECK(std::abs(same) < 0.05);
    CHECK(shifted > 1.0);
    CHECK(shifted > 20 * std::abs(same));
  }
  SECTION("deterministic by seed") {
    const FeatureRows a = gaussianRows(60, 4, 0.0, 1.0, 8), b = gaussianRows(50, 4, 0.5, 1.0, 9);
    const double k0 = kernelInceptionDistance(a, b, 5, 20, 42);
    CHECK(kernelInceptionDistance(a, b, 5, 20, 42) == k0);
    CHECK(kernelInceptionDistance(a, b, 5, 20, 43) != k0);
  }
  CHECK_THROWS_AS(kernelInceptionDistance({{1.f}}, {{1.f}, {2.f}}), ConfigError);
  CHECK_THROWS_AS(kernelInceptionDistance({{1.f}, {2.f}}, {{1.f}, {2.f}}, 0), ConfigError);
  CHECK_THROWS_AS(kernelInceptionDistance({{1.f}, {2.f}}, {{1.f, 0.f}, {2.f, 0.f}}), ConfigError);
}

TEST_CASE("image metrics: category KL", "[image_metrics]") {
  const double eps = 1e-6;
  CHECK(categoryKl({{"bed", 3}, {"chair", 1}}, {{"bed", 6}, {"chair", 2}}) == Approx(0.0).margin(1e-12));
  // p = (1/2, 1/2), q = (3/4, 1/4): 0.5 ln(0.5/0.75) + 0.5 ln(0.5/0.25) = 0.5 ln(4/3).
  const double kl = categoryKl({{"bed", 1}, {"chair", 1}}, {{"bed", 3}, {"chair", 1}});
  CHECK(kl == Approx(0.5 * std::log((0.5 + eps) / (0.75 + eps)) + 0.5 * std::log((0.5 + eps) / (0.25 + eps))));
  CHECK(kl == Approx(0.5 * std::log(4.0 / 3.0)).epsilon(1e-4));
  // A class absent from Q stays finite through eps; one absent from P adds nothing.
  CHECK(categoryKl({{"bed", 1}, {"lamp", 1}}, {{"bed", 5}, {"sofa", 0}}) ==
        Approx(0.5 * std::log((0.5 + eps) / (1 + eps)) + 0.5 * std::log((0.5 + eps) / eps)));
  CHECK(categoryKl({{"bed", 1}}, {{"bed", 1}, {"sofa", 1}}) == Approx(std::log((1 + eps) / (0.5 + eps))));
  CHECK_THROWS_AS(categoryKl({{"bed", 0}}, {{"bed", 1}}), ConfigError);
  CHECK_THROWS_AS(categoryKl({{"bed", 1}}, {{"bed", -1}}), ConfigError);
  CHECK_THROWS_AS(categoryKl({}, {{"bed", 1}}), ConfigError);
}

TEST_CASE("image metrics: TorchScript features of PNGs", "[image_metrics]") {
  ScratchDir tmp("image_metrics_features");
  const fs::path net = tmp.path / "tiny.pt";
  saveTiny(net);
  const Rgb8 c1(200, 10, 30), c2(0, 128, 255);
  const fs::path p1 = tmp.path / "solid1.png", p2 = tmp.path / "solid2.png", p3 = tmp.path / "halves.png",
                 p4 = tmp.path / "solid3.png";
  writePng(p1, solid(20, 16, c1));
  writePng(p2, solid(300, 310, c2));  // shrinking path
  writePng(p3, halves(32, 32, Rgb8(255, 0, 0), Rgb8(0, 0, 255)));
  writePng(p4, solid(8, 8, Rgb8(50, 60, 70)));

  const InceptionFeatures inception = InceptionFeatures::load(net);
  CHECK(inception.file() == net);
  const FeatureRows f = inception.features({p1, p2, p3}, 2);  // two batches
  REQUIRE(f.size() == 3);
  for (const auto& r : f) REQUIRE(r.size() == 6);  // return_features = true was passed

  SECTION("a solid colour: its values and their squares") {
    for (int c = 0; c < 3; ++c) {
      CHECK(f[0][c] == Approx(c1[c]).margin(1e-3));
      CHECK(f[0][3 + c] == Approx(double(c1[c]) * c1[c]).epsilon(1e-5).margin(1e-3));
      CHECK(f[1][c] == Approx(c2[c]).margin(1e-3));
    }
  }
  SECTION("a pattern: the means of the 299x299 bicubic resize, channels in RGB order") {
    const std::vector<float> px = resizeBicubicPil(readImage(p3), 299, 299);
    const std::size_t plane = 299 * 299;
    for (int c = 0; c < 3; ++c) {
      double s = 0, s2 = 0;
      for (std::size_t i = 0; i < plane; ++i)
        s += px[c * plane + i], s2 += double(px[c * plane + i]) * px[c * plane + i];
      CHECK(f[2][c] == Approx(s / plane).epsilon(1e-5));
      CHECK(f[2][3 + c] == Approx(s2 / plane).epsilon(1e-5));
    }
    CHECK(f[2][0] == Approx(127.5).margin(1.0));  // half red, half blue: symmetric
    CHECK(f[2][1] == Approx(0).margin(1e-3));
  }
  SECTION("FID: identical sets about 0, different sets clearly not") {
    const FeatureRows g = inception.features({p1, p4, p3});
    const double same = frechetDistance(f, f), diff = frechetDistance(f, g);
    CHECK(diff > 1e3);
    CHECK(std::abs(same) < 1e-9 * diff);
  }
  SECTION("a module without return_features is called with the image only") {
    const fs::path plain = tmp.path / "plain.pt";
    saveModule(plain, "def forward(self, x):\n    return torch.cat([x.mean([2, 3]), (x * x).mean([2, 3])], 1)\n");
    const FeatureRows g = InceptionFeatures::load(plain).features({p1, p2, p3}, 16);
    REQUIRE(g.size() == 3);
    for (std::size_t i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) CHECK(g[i][j] == Approx(f[i][j]));
  }
  SECTION("bad networks and files: errors naming the file") {
    const fs::path bad_shape = tmp.path / "four_d.pt";
    saveModule(bad_shape, "def forward(self, x):\n    return x\n");
    const InceptionFeatures four_d = InceptionFeatures::load(bad_shape);
    CHECK_THROWS_AS(four_d.features({p1}), FormatError);
    CHECK_THROWS_WITH(four_d.features({p1}), Catch::Contains("four_d.pt") && Catch::Contains("[1, D]"));
    const fs::path throws = tmp.path / "throws.pt";
    saveModule(throws, "def forward(self, x):\n    return x.view(7, -1, 5)\n");
    const InceptionFeatures failing = InceptionFeatures::load(throws);
    CHECK_THROWS_AS(failing.features({p1}), FormatError);
    CHECK_THROWS_WITH(failing.features({p1}), Catch::Contains("throws.pt") && Catch::Contains("forward failed"));

    const fs::path text = tmp.path / "not_a_model.pt";
    std::ofstream(text) << "this is not a TorchScript archive\n";
    CHECK_THROWS_AS(InceptionFeatures::load(text), FormatError);
    CHECK_THROWS_WITH(InceptionFeatures::load(text),
                      Catch::Contains("not_a_model.pt") && Catch::Contains("TorchScript"));
    CHECK_THROWS_AS(InceptionFeatures::load(tmp.path / "missing.pt"), IoError);
    CHECK_THROWS_WITH(InceptionFeatures::load(tmp.path / "missing.pt"), Catch::Contains("missing.pt"));
    CHECK_THROWS_WITH(parseDevice("tpu"), Catch::Contains("'tpu' is neither cpu nor cuda"));
    if (!torch::cuda::is_available())
      CHECK_THROWS_WITH(InceptionFeatures::load(net, Device::kCuda), Catch::Contains("no CUDA device"));
    CHECK_THROWS_AS(inception.features({tmp.path / "nowhere.png"}), IoError);
    CHECK_THROWS_WITH(inception.features({tmp.path / "nowhere.png"}), Catch::Contains("nowhere.png"));
  }
}

TEST_CASE("distribution metrics: KL of placed classes, FID/KID of top-down renders", "[image_metrics][eval]") {
  ScratchDir tmp("image_metrics_distribution");
  // Two bedrooms as results and as ground truth: the results place two beds and a
  // wardrobe, the truth a bed, a wardrobe and a nightstand.
  auto scene = [](const std::string& id, const std::vector<std::pair<std::string, float>>& objects) {
    ResultScene s;
    s.scene_id = id;
    s.room_type = "bedroom";
    s.floor = {{-2.f, -2.f}, {2.f, -2.f}, {2.f, 2.f}, {-2.f, 2.f}};
    for (const auto& [cls, x] : objects) {
      ResultObject o;
      o.index = static_cast<int>(s.objects.size());
      o.category = cls;
      o.anchor.position = {x, 0.4f, 0.f};
      o.anchor.size = {0.4f, 0.4f, 0.6f};
      o.box = o.anchor;
      s.objects.push_back(o);
    }
    return s;
  };
  const std::vector<fs::path> res = {tmp.path / "res" / "a", tmp.path / "res" / "b"};
  const std::vector<fs::path> gt = {tmp.path / "gt" / "a", tmp.path / "gt" / "b"};
  writeResultObjects(res[0] / "objects.json", scene("a", {{"double_bed", -1.f}, {"wardrobe", 1.f}}));
  writeResultObjects(res[1] / "objects.json", scene("b", {{"double_bed", 0.f}}));
  writeResultObjects(gt[0] / "objects.json", scene("a", {{"double_bed", -1.f}, {"wardrobe", 1.f}}));
  writeResultObjects(gt[1] / "objects.json", scene("b", {{"nightstand", 0.5f}}));

  DistributionOptions opt;
  opt.renders = tmp.path / "renders";
  Json j = distributionMetrics(res, gt, opt);
  // P = (1/3 bed, 1/3 wardrobe, 1/3 nightstand), Q = (2/3 bed, 1/3 wardrobe, 0).
  const double e = 1e-6, third = 1.0 / 3;
  const double kl = third * (std::log(third + e) - std::log(2 * third + e)) +
                    third * (std::log(third + e) - std::log(third + e)) + third * (std::log(third + e) - std::log(e));
  CHECK(j.at("KL").get<double>() == Approx(kl).epsilon(1e-9));
  CHECK_FALSE(j.contains("FID"));

  saveTiny(tmp.path / "tiny.pt");
  opt.inception = tmp.path / "tiny.pt";
  opt.image_size = 64;
  opt.kid_subsets = 4;
  j = distributionMetrics(res, gt, opt);
  CHECK(j.at("fid_images").at("generated") == 2);
  CHECK(j.at("fid_images").at("real") == 2);
  CHECK(fs::exists(opt.renders / "generated" / "a.png"));
  CHECK(fs::exists(opt.renders / "real" / "b.png"));
  const double fid = j.at("FID").get<double>();
  CHECK(fid > 1.0);
  // The same set on both sides: FID ≈ 0 (two samples of squared pixel values: the
  // rank-deficient covariances leave rounding of a few 1e-2 on values of 1e4).
  opt.real_pngs = opt.renders / "generated";
  CHECK(std::abs(distributionMetrics(res, gt, opt).at("FID").get<double>()) < 1e-3 * fid);
  // Neither real images nor ground truth: a clear error.
  opt.real_pngs.clear();
  CHECK_THROWS_AS(distributionMetrics(res, {}, opt), ConfigError);
}
