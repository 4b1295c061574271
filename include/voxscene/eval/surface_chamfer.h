// The Chamfer distance between two surfaces, from points sampled on each:
//
//   CD(A, B) = 1/2 ( mean_{a in P_A} d(a, P_B) + mean_{b in P_B} d(b, P_A) ),
//
// P_X `points` points drawn on X's triangles with probability proportional to their
// area, d the Euclidean distance to the nearest point of the other set (exact kd-tree
// search). Same units as the meshes (metres in the room frame), not squared, so a CD of
// 0.02 reads "the surfaces lie 2 cm apart on average". It compares surfaces, inner ones
// included, and sees neither solids nor mirroring beyond their effect on the points.
// Deterministic: the points depend only on the mesh and `seed`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/mesh.h"

namespace voxscene {

// `n` points on the surface of `mesh`, area-weighted, uniform on each triangle. Empty
// when the mesh has no area (no triangles, all degenerate) or n is 0.
std::vector<glm::vec3> sampleSurface(const Mesh& mesh, std::size_t n, std::uint64_t seed);

// Symmetric mean nearest-neighbour distance of two point sets (formula above);
// nullopt when either is empty.
std::optional<double> chamferDistance(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b);

// CD of two meshes from `points` samples each (seeds fixed): nullopt when either has no area.
std::optional<double> surfaceChamfer(const Mesh& a, const Mesh& b, std::size_t points = 4096);

}  // namespace voxscene
