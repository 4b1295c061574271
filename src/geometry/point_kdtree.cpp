#include "voxscene/geometry/point_kdtree.h"

#include <flann/flann.hpp>

namespace voxscene {

struct PointKdTree::Impl {
  std::vector<glm::vec3> points;  // glm::vec3 is three packed floats: FLANN's [N,3] rows
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> index;
};

namespace {
// flann::Matrix takes a non-const pointer; indexes and searches only read through it.
flann::Matrix<float> rows(const std::vector<glm::vec3>& p) {
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
  return flann::Matrix<float>(const_cast<float*>(&p.data()->x), p.size(), 3);
}
}  // namespace

PointKdTree::PointKdTree(std::vector<glm::vec3> points) : impl_(std::make_unique<Impl>()) {
  impl_->points = std::move(points);
  if (impl_->points.empty()) return;
  impl_->index = std::make_unique<flann::Index<flann::L2_Simple<float>>>(rows(impl_->points),
                                                                          flann::KDTreeSingleIndexParams(10));
  impl_->index->buildIndex();
}
PointKdTree::PointKdTree(PointKdTree&&) noexcept = default;
PointKdTree& PointKdTree::operator=(PointKdTree&&) noexcept = default;
PointKdTree::~PointKdTree() = default;

bool PointKdTree::empty() const { return !impl_->index; }

std::vector<float> PointKdTree::nearestSquared(const std::vector<glm::vec3>& queries) const {
  if (!impl_->index || queries.empty()) return {};
  const std::size_t n = queries.size();
  std::vector<std::size_t> idx(n);
  std::vector<float> dist(n);
  flann::Matrix<std::size_t> im(idx.data(), n, 1);
  flann::Matrix<float> dm(dist.data(), n, 1);
  impl_->index->knnSearch(rows(queries), im, dm, 1, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED, 0.0f, false));
  return dist;  // L2_Simple: squared distances
}

}  // namespace voxscene
