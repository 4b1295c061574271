#include "voxscene/retrieve/soft_chamfer.h"

// Hardware popcount (every x86-64 CPU since 2008; the default target lacks it and
// __builtin_popcountll becomes a library call, 5x slower here).
#if defined(__x86_64__)
#pragma GCC target("popcnt")
#endif

#include <algorithm>
#include <cmath>
#include <functional>


#include "voxscene/error.h"

namespace voxscene {

GaussianTable::GaussianTable(float sigma, int k) : sigma_(sigma), resolution_(k) {
  VOX_CHECK(sigma > 0.f && k >= 1);
  const std::size_t n = 3u * static_cast<std::size_t>(k - 1) * (k - 1) + 1;
  table_.resize(n);
  const double inv = 1.0 / (2.0 * static_cast<double>(sigma) * sigma);
  for (std::size_t d2 = 0; d2 < n; ++d2) table_[d2] = std::exp(-static_cast<double>(d2) * inv);
}

namespace {

// Mean of the kernel over `from`'s points, distances from `to`'s distance transform.
// Points inside `to` (distance 0, kernel exactly 1) are counted by popcount; the others
// are summed in ascending cell order. The kd-tree path sums in the same order.
double meanKernel(const UnitShape& from, const UnitShape& to, const GaussianTable& g) {
  std::size_t inside = 0;
  double sum = 0.0;
  const std::uint16_t* d = to.sq_dist.data();
  const std::size_t words = from.bits.size();
  for (std::size_t w = 0; w < words; ++w) {
    const std::uint64_t f = from.bits[w], t = to.bits[w];
    inside += static_cast<std::size_t>(__builtin_popcountll(f & t));
    for (std::uint64_t m = f & ~t; m; m &= m - 1) sum += g(d[(w << 6) | static_cast<unsigned>(__builtin_ctzll(m))]);
  }
  return (static_cast<double>(inside) + sum) / static_cast<double>(from.points.size());
}

// The same from per-point squared distances in `from.points` order (ascending cells).
double meanKernel(const std::vector<float>& d2, const GaussianTable& g) {
  std::size_t inside = 0;
  double sum = 0.0;
  for (float v : d2) {
    const auto i = static_cast<std::uint32_t>(std::lround(v));
    if (i == 0)
      ++inside;
    else
      sum += g(i);
  }
  return (static_cast<double>(inside) + sum) / static_cast<double>(d2.size());
}

}  // namespace

double softChamfer(const UnitShape& q, const UnitShape& c, const GaussianTable& g) {
  VOX_CHECK_EQ(q.resolution, g.resolution());
  VOX_CHECK_EQ(c.resolution, g.resolution());
  if (q.empty() || c.empty()) return 0.0;
  return 0.5 * (meanKernel(q, c, g) + meanKernel(c, q, g));
}

namespace {
// Upper bound of the mean kernel of `from`'s points against `to`: a point inside shell s
// but not shell s-1 has sq_dist > kShellSq[s-1], so its kernel is at most
// g(kShellSq[s-1] + 1) (squared distances are integers).
double meanKernelBound(const UnitShape& from, const UnitShape& to, const GaussianTable& g) {
  const std::size_t words = from.bits.size();
  std::size_t count[UnitShape::kShells + 1] = {0};
  const std::uint64_t* f = from.bits.data();
  const std::uint64_t* t0 = to.bits.data();
  for (std::size_t w = 0; w < words; ++w) count[0] += __builtin_popcountll(f[w] & t0[w]);
  for (int s = 0; s < UnitShape::kShells; ++s) {
    const std::uint64_t* t = to.shells.data() + s * words;
    std::size_t c = 0;
    for (std::size_t w = 0; w < words; ++w) c += __builtin_popcountll(f[w] & t[w]);
    count[s + 1] = c;
  }
  const double n = static_cast<double>(from.points.size());
  double sum = static_cast<double>(count[0]);
  std::uint32_t prev = 0;
  for (int s = 0; s < UnitShape::kShells; ++s) {
    sum += static_cast<double>(count[s + 1] - count[s]) * g(prev + 1);
    prev = UnitShape::kShellSq[s];
  }
  sum += (n - static_cast<double>(count[UnitShape::kShells])) * g(prev + 1);
  return sum / n;
}
}  // namespace

double softChamferUpperBound(const UnitShape& q, const UnitShape& c, const GaussianTable& g) {
  if (q.empty() || c.empty()) return 0.0;
  return 0.5 * (meanKernelBound(q, c, g) + meanKernelBound(c, q, g));
}

std::vector<ScoredCandidate> topSoftChamfer(const UnitShape& q, const std::vector<const UnitShape*>& candidates,
                                            int k, const GaussianTable& g, std::size_t* scored) {
  const std::size_t n = candidates.size();
  std::vector<std::pair<double, int>> order(n);  // bound, candidate
  for (std::size_t i = 0; i < n; ++i) order[i] = {softChamferUpperBound(q, *candidates[i], g), static_cast<int>(i)};
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<ScoredCandidate> out;
  std::vector<double> best;  // the k best exact scores, descending
  const std::size_t kk = static_cast<std::size_t>(std::max(k, 1));
  // Slack: the bound and the score are rounded differently.
  constexpr double kSlack = 1e-12;
  for (const auto& [bound, i] : order) {
    if (best.size() >= kk && bound < best[kk - 1] - kSlack) break;
    const double sc = softChamfer(q, *candidates[i], g);
    out.push_back({i, sc});
    best.insert(std::upper_bound(best.begin(), best.end(), sc, std::greater<double>()), sc);
    if (best.size() > kk) best.pop_back();
  }
  std::sort(out.begin(), out.end(), [](const ScoredCandidate& a, const ScoredCandidate& b) {
    return a.score != b.score ? a.score > b.score : a.candidate < b.candidate;
  });
  if (scored) *scored = out.size();
  return out;
}

namespace {
// The occupied cells' coordinates (cells of the unit space).
std::vector<glm::vec3> cellPoints(const UnitShape& s) {
  const std::uint32_t k = static_cast<std::uint32_t>(s.resolution);
  std::vector<glm::vec3> c;
  c.reserve(s.points.size());
  for (std::uint32_t p : s.points)
    c.emplace_back(static_cast<float>(p % k), static_cast<float>((p / k) % k), static_cast<float>(p / (k * k)));
  return c;
}
}  // namespace

KdTreeShape::KdTreeShape(const UnitShape& shape) : shape_(&shape), tree_(cellPoints(shape)) {}

std::vector<float> KdTreeShape::nearestSquared(const UnitShape& other) const {
  return tree_.nearestSquared(cellPoints(other));
}

double softChamfer(const KdTreeShape& q, const KdTreeShape& c, const GaussianTable& g) {
  if (q.shape().empty() || c.shape().empty()) return 0.0;
  return 0.5 * (meanKernel(c.nearestSquared(q.shape()), g) + meanKernel(q.nearestSquared(c.shape()), g));
}

}  // namespace voxscene
