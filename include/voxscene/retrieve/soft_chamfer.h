// The Soft Chamfer Score (Method, "Anisotropy Asset Retrieval"):
//   S(Q, C) = 1/2 ( mean_{q in Q} exp(-d(q,C)^2 / 2 sigma^2)
//                 + mean_{c in C} exp(-d(c,Q)^2 / 2 sigma^2) ),
// d the Euclidean distance to the nearest point of the other set, sigma in cells of the
// unit space (K_A voxels). S is in [0, 1]; 1 iff Q == C; 0 when either set is empty.
//
// Two paths give d, with bitwise-identical scores (the squared distances between cell
// centres are integers and both paths sum the same table entries in the same order):
//  - distance transforms: one lookup per point in the other shape's `sq_dist` (fast,
//    the default);
//  - kd-trees (KdTreeShape over a PointKdTree): the exact reference, also the path
//    for point sets that are not on the grid.
#pragma once

#include <vector>

#include "voxscene/geometry/point_kdtree.h"
#include "voxscene/retrieve/unit_shape.h"

namespace voxscene {

enum class DistanceBackend { kDistanceTransform, kKdTree };

// exp(-d2 / 2 sigma^2) for every integer squared distance d2 a K^3 grid can hold.
class GaussianTable {
 public:
  GaussianTable(float sigma_cells, int resolution);
  double operator()(std::uint32_t d2) const { return d2 < table_.size() ? table_[d2] : 0.0; }
  float sigma() const { return sigma_; }
  int resolution() const { return resolution_; }

 private:
  float sigma_;
  int resolution_;
  std::vector<double> table_;
};

// Distance-transform path. Both shapes of the table's resolution.
double softChamfer(const UnitShape& q, const UnitShape& c, const GaussianTable& g);

// An upper bound of softChamfer(q, c, g) from popcounts of the distance shells alone
// (no per-point lookup): a few microseconds at 32^3.
double softChamferUpperBound(const UnitShape& q, const UnitShape& c, const GaussianTable& g);

struct ScoredCandidate {
  int candidate = -1;  // position in the `candidates` argument
  double score = 0.0;  // exact softChamfer
};
// The exact top `k` of softChamfer(q, *candidates[i], g), best first, ties by position:
// the same as scoring all and sorting (stable), but candidates whose upper bound is
// below the k-th best exact score are never scored. More than k may be returned (every
// scored candidate, sorted). `scored` (optional) receives how many were scored.
std::vector<ScoredCandidate> topSoftChamfer(const UnitShape& q, const std::vector<const UnitShape*>& candidates,
                                            int k, const GaussianTable& g, std::size_t* scored = nullptr);

// A kd-tree over a shape's occupied cell centres (exact single-tree search).
class KdTreeShape {
 public:
  explicit KdTreeShape(const UnitShape& shape);

  const UnitShape& shape() const { return *shape_; }
  // Squared distance (cells^2) from every occupied cell of `other` (in its `points`
  // order) to the nearest cell of this shape. Empty when this shape is empty.
  std::vector<float> nearestSquared(const UnitShape& other) const;

 private:
  const UnitShape* shape_;  // not owned; must outlive the tree
  PointKdTree tree_;
};

// Kd-tree path: the same score as softChamfer(q.shape(), c.shape(), g).
double softChamfer(const KdTreeShape& q, const KdTreeShape& c, const GaussianTable& g);

}  // namespace voxscene
