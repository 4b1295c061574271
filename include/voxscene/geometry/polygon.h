// Simple polygons in the floor plane, as [x, z] pairs (room frame, metres).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace voxscene {

using Polygon2 = std::vector<glm::vec2>;  // [N] (x, z), no repeated closing vertex

// Signed area (positive when counter-clockwise in the x–z plane).
double signedArea(const Polygon2& poly);
// The axis-aligned bounds of the vertices; `poly` must not be empty.
struct PolygonBounds {
  glm::vec2 lo, hi;
  glm::vec2 extent() const { return hi - lo; }
};
PolygonBounds polygonBounds(const Polygon2& poly);
// Returns a copy oriented counter-clockwise, with a repeated closing vertex removed.
Polygon2 normalisePolygon(const Polygon2& poly);
// Even-odd point-in-polygon test; points on the boundary may go either way.
bool pointInPolygon(const Polygon2& poly, const glm::vec2& p);
// Distance from `p` to the polygon's boundary (same units); 0 on it.
float distanceToPolygonBoundary(const Polygon2& poly, const glm::vec2& p);
// True when no two non-adjacent edges intersect.
bool isSimplePolygon(const Polygon2& poly);
// isSimplePolygon tests every pair of edges, O(n^2): 50 000 vertices (a 2 MB file) took
// minutes. Readers refuse floors with more vertices than this before testing them
// (room floors have tens).
inline constexpr std::size_t kMaxFloorVertices = 10000;
// Ear-clipping triangulation of a simple polygon (either orientation): [N-2] index
// triples into `poly`, counter-clockwise in the x–z plane. Empty for fewer than 3 points.
std::vector<glm::ivec3> triangulatePolygon(const Polygon2& poly);

// The outline of a triangulated floor (3D-FRONT floor meshes, ATISS floor_plan_faces):
// `triangles` index `points` ((x, z), metres), one mesh or several with global indices.
// Points closer than 0.1 mm are welded, edges are split at points lying on them
// (T-junctions between floor pieces), shared edges cancel, and the boundary edges are
// chained into loops (at a vertex with several ways on, the leftmost turn, so loops that
// touch at a vertex stay apart). Returns the loop of largest area, counter-clockwise,
// without vertices where it runs straight on; empty when no loop closes.
std::vector<glm::dvec2> largestBoundaryLoop(const std::vector<glm::dvec2>& points,
                                            const std::vector<glm::ivec3>& triangles);

}  // namespace voxscene
