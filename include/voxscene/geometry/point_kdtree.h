// Exact nearest-neighbour search over a fixed set of 3D points: FLANN's single kd-tree
// (leaves of 10, unlimited checks) behind a pimpl, for the Soft Chamfer's reference path
// (retrieve/soft_chamfer.h) and the Chamfer distance of surfaces (eval/surface_chamfer.h).
#pragma once

#include <memory>
#include <vector>

#include <glm/glm.hpp>

namespace voxscene {

class PointKdTree {
 public:
  // `points` [N], any units; the tree keeps its own copy.
  explicit PointKdTree(std::vector<glm::vec3> points);
  PointKdTree(PointKdTree&&) noexcept;
  PointKdTree& operator=(PointKdTree&&) noexcept;
  ~PointKdTree();

  bool empty() const;
  // [queries.size()] squared distance (units²) from each query to its nearest point;
  // empty when the tree or `queries` is.
  std::vector<float> nearestSquared(const std::vector<glm::vec3>& queries) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxscene
