// The M3D-Shelf spatial-validity metrics of the paper (Appendix "Evaluation Metric
// Calculation Details", "M3D-Shelf spatial validity"), on the placed CAD meshes of the
// N evaluated objects of a shelf scene and the shelf (largeshelf) structure.
//
// Frame: the shelf frame of shelfFrameMatrix(): yaw removed, so the shelf box is
// axis-aligned, its opening face is z_max (docs/formats.md §1: front faces +Z; synth's shelves
// are open at +Z), origin below the box centre on y = 0. Heights stay room heights.
// The box Ω_S spans [−hx, hx] × [cy − hy, cy + hy] × [−hz, hz] there.
//
//   Ω_S^{+η}   Ω_S grown by η_open = 0.012 m on the opening face z_max and by
//              η_other = 0.036 m on the five other faces (paper's margins).
//   V_i^out    voxels of V_i (solid set at s_e) whose centre lies outside Ω_S^{+η}.
//   benign     an out voxel that leaves through the opening only: z > hz + η_open and its
//              projection along z inside the opening aperture |x| ≤ hx, |y − cy| ≤ hy.
//   R_o = (1/N) Σ_i 1[V_i^out has a voxel that is not benign]
//   R_s = (1/N) Σ_i 1[T_S ∩ B_i^- ≠ ∅], B_i^- the object's AABB (shelf frame, of its mesh
//         vertices) shrunk by the intrusion margin on every side, T_S the shelf triangles;
//         the overlap test is the exact separating-axis test of triangleOverlapsAabb().
//   R_f = (1/N) Σ_i 1[h_i^sup undefined ∨ h_i^bottom − h_i^sup > δ], h_i^bottom the lowest
//         vertex of the object, h_i^sup the highest support surface on the vertical
//         line through the centre of its AABB, at or below the AABB's centre height.
//   I_p, OR  geometry_metrics.h's formulas over the contained objects only (those not
//            counted by R_o); a scene with fewer than two contained objects has I_p = 0.
//
// Where the paper is silent (stated here, changeable in ShelfMetricOptions):
//  - the intrusion margin of R_s is 0.012 m (the open-face margin, one s_e voxel at the
//    paper's shelf pitch): an object resting on a board, or sunk into it by less than
//    that, does not collide. An axis shorter than twice the margin shrinks to its
//    centre plane (a 1 cm plate becomes a horizontal rectangle at mid-height).
//  - δ of R_f is 0.012 m as well (one s_e voxel).
//  - supports are the shelf triangles and the other evaluated objects' triangles
//    (stacked items are supported); the floor is not a support (nothing on a shelf
//    rests on the room floor); triangles seen edge-on from above are ignored.
//  - the opening aperture is the un-grown opening face of the shelf box.
//  - Ω_S is the box of the first structure of class largeshelf (else the first
//    structure); T_S are the triangles of every structure mesh.
//  - R_o, R_s and R_f use all N evaluated objects (placed, with an asset mesh).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/geometry/aabb.h"
#include "voxscene/geometry/box.h"
#include "voxscene/geometry/mesh.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/voxel/dense_grid.h"

namespace voxscene {

struct ShelfMetricOptions {
  float open_face_margin = 0.012f;   // η on the opening face z_max, metres (paper)
  float other_face_margin = 0.036f;  // η on the other five faces, metres (paper)
  float intrusion_margin = 0.012f;   // shrink of B_i for R_s, metres (paper silent)
  float float_tolerance = 0.012f;    // δ of R_f, metres (paper silent)
};

// The shelf of a shelf scene, room frame.
struct ShelfGeometry {
  Box volume;  // Ω_S: centre, half extents, yaw; its canonical +Z face is the opening
  Mesh mesh;   // T_S: every structure mesh fitted to its box
};

// Room frame -> shelf frame (see the top of this file): translate by (−cx, 0, −cz), then
// undo the yaw of `volume`.
glm::mat4 shelfFrameMatrix(const Box& volume);

// The shelf of a result scene: Ω_S from its structure and T_S from the structure meshes
// (resolved against `objects_json`, fitted with boxFitMatrix). Throws FormatError naming
// `objects_json` and the field when the scene has no structure ("structure") or a
// structure has no mesh ("structure[i].mesh"); IoError / FormatError from reading a mesh.
ShelfGeometry shelfGeometryFromResult(const ResultScene& scene, const std::filesystem::path& objects_json);

// Exact triangle–box overlap (separating-axis test over the 3 box axes, the triangle
// normal and the 9 edge × axis cross products; Akenine-Möller), in double precision.
// Closed sets: touching counts as overlapping. A box with zero extent on an axis is a
// rectangle (or segment, point) and is tested as such.
bool triangleOverlapsAabb(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const Aabb& box);

// `box` shrunk by `margin` on every side; an axis shorter than 2·margin collapses to its
// centre.
Aabb shrunkAabb(const Aabb& box, float margin);

struct ShelfObjectVerdict {
  bool out = false;        // counted by R_o
  bool spill = false;      // has benign voxels (through the opening) but is not `out`
  bool collides = false;   // counted by R_s
  bool floating = false;   // counted by R_f
  std::size_t voxels_out = 0;  // |V_i^out| (benign voxels included)
  float bottom = 0.f;                 // h_i^bottom, metres
  std::optional<float> support;       // h_i^sup, metres
};

struct ShelfMetrics {
  double R_o = 0, R_s = 0, R_f = 0;  // shares of the N objects; 0 when N = 0
  double I_p = 0, OR = 0;            // fractions, over the contained objects
  std::size_t objects = 0, contained = 0;
  std::vector<ShelfObjectVerdict> verdicts;  // [N], in input order
};

// `meshes`: [N] the placed object meshes, room frame, metres; `solids`: [N] their solid
// voxel sets on `lattice` (solidVoxelSets of geometry_metrics.h); sizes must agree.
ShelfMetrics shelfMetrics(const ShelfGeometry& shelf, const std::vector<Mesh>& meshes,
                          const std::vector<OccupancyGrid>& solids, const Lattice& lattice,
                          const ShelfMetricOptions& opt = {});

}  // namespace voxscene
