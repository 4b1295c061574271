// The statistical metrics of `voxscene evaluate`: Inception features of the top-down
// semantic renders (docs/formats.md `topdown.png`), FID and KID between two feature sets
// (clean-fid's definitions), and the category KL of ATISS / DiffuScene.
//
//   FID = ‖μ_a − μ_b‖² + Tr(Σ_a + Σ_b − 2 (Σ_a Σ_b)^{1/2})          (paper, Appendix)
//   KID = mean over subsets of the unbiased MMD² with k(x, y) = (x·y / D + 1)³
//   KL  = Σ_c p_c (ln(p_c + ε) − ln(q_c + ε)),  ε = 1e-6,  natural log,
//         p = ground-truth class frequencies, q = generated ones (each normalised to 1)
//         (the paper does not define it; this is ATISS / DiffuScene `categorical_kl`)
//
// The feature protocol is clean-fid's ("clean" mode): each PNG read as 8-bit RGB,
// resized to 299 × 299 per channel in float with PIL's bicubic filter (antialiased
// when shrinking, no quantisation after), clipped to [0, 255], fed as floats 0..255;
// the network normalises internally.
//
// How to get the real network (not needed for tests, which build a tiny stand-in):
//   1. clean-fid's Inception is already TorchScript: `pip install clean-fid`, run any
//      cleanfid call once (it downloads `inception-2015-12-05.pt`, the NVlabs
//      StyleGAN2-ADA metrics network, into /tmp), or fetch that file directly.
//   2. Pass it as `--inception inception-2015-12-05.pt`. Its forward is
//      `forward(img, return_features: bool=False, ...)`; we pass return_features=True
//      and get [N, 2048] pool features: clean-fid's (it calls the inner `layers` on
//      (x − 128) / 128; forward does the same after a resize that is a no-op at 299²).
//   3. Or trace your own: wrap pytorch-fid's InceptionV3([3]) (it wants [0, 1]: divide
//      by 255) or torchvision's inception_v3 (fc = Identity, ImageNet normalisation) so
//      forward takes [N,3,299,299] floats 0..255 and returns the 2048-d pool features
//      flattened to [N, 2048]; then
//      `torch.jit.trace(wrapper.eval(), torch.zeros(1,3,299,299)).save("inception.pt")`.
//      pytorch-fid's port of the same weights comes close to clean-fid; torchvision's
//      ImageNet weights give other numbers: say which network a table used.
// KID is returned raw; tables that print KID × 10³ scale it themselves.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "voxscene/render/image.h"
#include "voxscene/util/device.h"

namespace voxscene {

// Feature vectors, one row per image: [N][D] float32; every row has the same D.
using FeatureRows = std::vector<std::vector<float>>;

// A TorchScript image-feature network (Inception for FID/KID). Torch stays in the .cpp.
class InceptionFeatures {
 public:
  static constexpr int kInputSize = 299;  // clean-fid's Inception input, pixels

  // Loads a TorchScript module onto `device`.
  // Throws IoError when `file` is missing, FormatError naming it when it is not a
  // TorchScript module, ConfigError for a bad device.
  static InceptionFeatures load(const std::filesystem::path& file, Device device = Device::kCpu);

  InceptionFeatures(InceptionFeatures&&) noexcept;
  InceptionFeatures& operator=(InceptionFeatures&&) noexcept;
  ~InceptionFeatures();

  // Features of `pngs`, in order: [pngs.size()][D], D whatever the network returns
  // (2048 for Inception), run `batch` images at a time, without autograd.
  // If the module's forward has a `return_features` argument it is passed true.
  // Throws IoError naming an unreadable image; FormatError naming the module file when
  // forward fails or does not return a 2-D [N, D] tensor.
  FeatureRows features(const std::vector<std::filesystem::path>& pngs, int batch = 16) const;

  const std::filesystem::path& file() const;

 private:
  struct Impl;
  explicit InceptionFeatures(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The clean-fid resize: PIL's Image.resize(BICUBIC) on each channel as a float image
// (a = −0.5 cubic, half-pixel centres, kernel widened by the scale when shrinking,
// weights cut at the border and renormalised), then clipped to [0, 255].
// Why our own and not torch's interpolate: torch 1.13 bicubic uses a = −0.75, clamps
// at borders and has no antialiasing, so renders larger than 299 would alias.
// Returns planar [3][height][width] float, 0..255.
std::vector<float> resizeBicubicPil(const Image& img, int width, int height);

// FID between two feature sets (same D, at least 2 rows each): unbiased covariances
// (N − 1), Tr (Σ_a Σ_b)^{1/2} = Σ √λ_i with λ the eigenvalues of the symmetric
// Σ_a^{1/2} Σ_b Σ_a^{1/2} (tiny negative ones clamped to 0), all in double.
// Not clamped: identical sets give ≈ 0, possibly −1e-12. Cost O(N D² + D³).
// Throws ConfigError for too few rows or unequal D, FormatError for a NaN / inf.
double frechetDistance(const FeatureRows& a, const FeatureRows& b);

// clean-fid's KID: `subsets` times, m = min(subset_size, |a|, |b|) rows drawn without
// replacement from each set, MMD² = [Σ_{i≠j} k(x_i,x_j) + k(y_i,y_j)] / (m(m−1))
// − 2 Σ_{i,j} k(x_i,y_j) / m²; the mean is returned (unbiased: can be slightly
// negative). Deterministic for a given `seed`. Cost O(subsets · m² · D).
// Throws ConfigError when m < 2, subsets < 1 or the D differ; FormatError for NaN / inf.
double kernelInceptionDistance(const FeatureRows& a, const FeatureRows& b, int subsets = 100, int subset_size = 1000,
                               std::uint64_t seed = 0);

// KL(P_gt ‖ Q_generated) over the union of class names, from per-class object counts
// (any non-negative scale: they are normalised). ε = 1e-6 inside the logs, as in
// ATISS / DiffuScene `categorical_kl`, keeps a class missing from Q finite
// (≈ p_c · 13.8). Throws ConfigError for a negative count or an all-zero map.
double categoryKl(const std::map<std::string, double>& p_counts, const std::map<std::string, double>& q_counts);

}  // namespace voxscene
