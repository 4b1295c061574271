#include "voxscene/retrieve/soft_chamfer.h"

#include <cmath>

#include <flann/flann.hpp>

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

struct KdTreeShape::Impl {
  std::vector<float> coords;  // [N,3] cell coordinates
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> index;
};

namespace {
std::vector<float> cellCoords(const UnitShape& s) {
  const std::uint32_t k = static_cast<std::uint32_t>(s.resolution);
  std::vector<float> c;
  c.reserve(3 * s.points.size());
  for (std::uint32_t p : s.points) {
    c.push_back(static_cast<float>(p % k));
    c.push_back(static_cast<float>((p / k) % k));
    c.push_back(static_cast<float>(p / (k * k)));
  }
  return c;
}
}  // namespace

KdTreeShape::KdTreeShape(const UnitShape& shape) : shape_(&shape), impl_(std::make_unique<Impl>()) {
  if (shape.empty()) return;
  impl_->coords = cellCoords(shape);
  flann::Matrix<float> data(impl_->coords.data(), shape.points.size(), 3);
  impl_->index = std::make_unique<flann::Index<flann::L2_Simple<float>>>(data, flann::KDTreeSingleIndexParams(10));
  impl_->index->buildIndex();
}
KdTreeShape::KdTreeShape(KdTreeShape&&) noexcept = default;
KdTreeShape& KdTreeShape::operator=(KdTreeShape&&) noexcept = default;
KdTreeShape::~KdTreeShape() = default;

std::vector<float> KdTreeShape::nearestSquared(const UnitShape& other) const {
  if (!impl_->index || other.empty()) return {};
  std::vector<float> q = cellCoords(other);
  const std::size_t n = other.points.size();
  std::vector<std::size_t> idx(n);
  std::vector<float> dist(n);
  flann::Matrix<float> qm(q.data(), n, 3);
  flann::Matrix<std::size_t> im(idx.data(), n, 1);
  flann::Matrix<float> dm(dist.data(), n, 1);
  flann::SearchParams sp(flann::FLANN_CHECKS_UNLIMITED, 0.0f, false);
  impl_->index->knnSearch(qm, im, dm, 1, sp);
  return dist;  // L2_Simple: squared distances
}

double softChamfer(const KdTreeShape& q, const KdTreeShape& c, const GaussianTable& g) {
  if (q.shape().empty() || c.shape().empty()) return 0.0;
  return 0.5 * (meanKernel(c.nearestSquared(q.shape()), g) + meanKernel(q.nearestSquared(c.shape()), g));
}

}  // namespace voxscene
