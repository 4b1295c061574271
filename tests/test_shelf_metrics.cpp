#include <catch2/catch.hpp>

#include "test_meshes.h"
#include "voxscene/eval/geometry_metrics.h"
#include "voxscene/eval/shelf_metrics.h"

using namespace voxscene;

namespace {

// An open-front shelf: Ω_S = x [-0.5, 0.5], y [0, 1], z [-0.2, 0.2], open at +Z.
// Boards: plinth y [0, 0.1] (top 0.1), middle y [0.5, 0.52] (top 0.52), top y [0.98, 1];
// sides x [-0.5, -0.48] and [0.48, 0.5]; back z [-0.2, -0.18].
ShelfGeometry testShelf() {
  ShelfGeometry s;
  s.volume.position = {0.f, 0.5f, 0.f};
  s.volume.size = {0.5f, 0.5f, 0.2f};
  s.volume.category = "largeshelf";
  s.mesh.append(testmesh::box({-0.48f, 0.f, -0.18f}, {0.48f, 0.1f, 0.2f}));
  s.mesh.append(testmesh::box({-0.48f, 0.5f, -0.18f}, {0.48f, 0.52f, 0.2f}));
  s.mesh.append(testmesh::box({-0.48f, 0.98f, -0.18f}, {0.48f, 1.f, 0.2f}));
  s.mesh.append(testmesh::box({-0.5f, 0.f, -0.2f}, {-0.48f, 1.f, 0.2f}));
  s.mesh.append(testmesh::box({0.48f, 0.f, -0.2f}, {0.5f, 1.f, 0.2f}));
  s.mesh.append(testmesh::box({-0.48f, 0.f, -0.2f}, {0.48f, 1.f, -0.18f}));
  return s;
}

constexpr float kPitch = 0.02f;

ShelfMetrics evaluateShelf(const std::vector<Mesh>& objects, const ShelfMetricOptions& opt = {}) {
  return shelfMetrics(testShelf(), objects, solidVoxelSets(objects, kPitch, 1), Lattice{kPitch, glm::vec3(0.f)}, opt);
}

}  // namespace

TEST_CASE("triangle-AABB SAT: an edge axis separates a triangle past the box's corner", "[eval][shelf]") {
  Aabb box;
  box.add({-1.f, -1.f, -1.f});
  box.add({1.f, 1.f, 1.f});
  // In z = 0, beyond the line x + y = 2.1: each coordinate range overlaps the box and
  // the plane cuts it, only the axis (1, 1, 0) (edge × Z) separates.
  CHECK_FALSE(triangleOverlapsAabb({0.5f, 1.6f, 0.f}, {1.6f, 0.5f, 0.f}, {1.6f, 1.6f, 0.f}, box));
  // Across the line x + y = 1.9 it covers the corner (1, 1, 0).
  CHECK(triangleOverlapsAabb({0.5f, 1.4f, 0.f}, {1.4f, 0.5f, 0.f}, {1.6f, 1.6f, 0.f}, box));
  // A large triangle through the middle, none of its vertices inside.
  CHECK(triangleOverlapsAabb({-5.f, 0.f, -5.f}, {5.f, 0.f, -5.f}, {0.f, 0.f, 5.f}, box));
  // Touching the top face counts; a hair above does not.
  CHECK(triangleOverlapsAabb({-0.5f, 1.f, -0.5f}, {0.5f, 1.f, -0.5f}, {0.f, 1.f, 0.5f}, box));
  CHECK_FALSE(triangleOverlapsAabb({-0.5f, 1.001f, -0.5f}, {0.5f, 1.001f, -0.5f}, {0.f, 1.001f, 0.5f}, box));
  // In the plane x + y + z = 3.3, past the corner (1, 1, 1) (sum 3): only the normal
  // separates; in x + y + z = 2.9 it cuts the corner off.
  CHECK_FALSE(triangleOverlapsAabb({5.f, -0.85f, -0.85f}, {-0.85f, 5.f, -0.85f}, {-0.85f, -0.85f, 5.f}, box));
  CHECK(triangleOverlapsAabb({4.9f, -1.f, -1.f}, {-1.f, 4.9f, -1.f}, {-1.f, -1.f, 4.9f}, box));
}

TEST_CASE("shrunkAabb: every side moves in, a thin axis collapses to its centre", "[eval][shelf]") {
  Aabb b;
  b.add({0.f, 0.f, 0.f});
  b.add({1.f, 0.01f, 0.5f});
  const Aabb s = shrunkAabb(b, 0.1f);
  CHECK(s.lo.x == Approx(0.1f));
  CHECK(s.hi.x == Approx(0.9f));
  CHECK(s.lo.y == Approx(0.005f));
  CHECK(s.hi.y == Approx(0.005f));
  CHECK(s.lo.z == Approx(0.1f));
  CHECK(s.hi.z == Approx(0.4f));
}

TEST_CASE("supportHeight: the highest surface below the start, none beside or above", "[eval][shelf]") {
  const Mesh board = testmesh::box({0.f, 0.4f, 0.f}, {1.f, 0.5f, 1.f});
  const Mesh ground = testmesh::quadY(0.f, {0.f, 0.f}, {2.f, 2.f});
  const std::vector<const Mesh*> supports{&board, &ground};
  CHECK(*supportHeight(supports, {0.5f, 0.5f}, 0.9f) == Approx(0.5f));
  CHECK(*supportHeight(supports, {1.5f, 0.5f}, 0.9f) == Approx(0.f));  // beside the board
  CHECK(*supportHeight(supports, {0.5f, 0.5f}, 0.3f) == Approx(0.f));  // under it
  CHECK_FALSE(supportHeight(supports, {3.f, 3.f}, 0.9f));
  CHECK_FALSE(supportHeight({&board}, {0.5f, 0.5f}, 0.2f));
}

TEST_CASE("R_f: a cup above the plinth floats, one on it does not", "[eval][shelf]") {
  // Bottom 0.15 over the plinth top 0.1: 0.05 m > δ = 0.012 m.
  const Mesh floating = testmesh::box({-0.3f, 0.15f, -0.05f}, {-0.2f, 0.25f, 0.05f});
  const Mesh resting = testmesh::box({0.2f, 0.1f, -0.05f}, {0.3f, 0.2f, 0.05f});
  ShelfMetrics m = evaluateShelf({floating});
  CHECK(m.R_f == 1.0);
  REQUIRE(m.verdicts[0].support);
  CHECK(*m.verdicts[0].support == Approx(0.1f));
  CHECK(m.verdicts[0].bottom == Approx(0.15f));
  m = evaluateShelf({resting});
  CHECK(m.R_f == 0.0);
  CHECK(m.R_s == 0.0);
  m = evaluateShelf({floating, resting});
  CHECK(m.R_f == 0.5);
  // A larger δ forgives the 5 cm gap.
  ShelfMetricOptions lax;
  lax.float_tolerance = 0.06f;
  CHECK(evaluateShelf({floating}, lax).R_f == 0.0);
}

TEST_CASE("R_f: a cup stacked on a box is supported by it, one outside the shelf has no support", "[eval][shelf]") {
  const Mesh base = testmesh::box({-0.3f, 0.1f, -0.05f}, {-0.2f, 0.2f, 0.05f});
  const Mesh stacked = testmesh::box({-0.29f, 0.2f, -0.04f}, {-0.21f, 0.28f, 0.04f});
  ShelfMetrics m = evaluateShelf({base, stacked});
  CHECK(m.R_f == 0.0);
  CHECK(*m.verdicts[1].support == Approx(0.2f));
  CHECK(evaluateShelf({stacked}).R_f == 1.0);  // without its base: 0.1 m above the plinth
  const Mesh outside = testmesh::box({1.5f, 0.3f, -0.05f}, {1.6f, 0.4f, 0.05f});
  m = evaluateShelf({outside});
  CHECK(m.R_f == 1.0);
  CHECK_FALSE(m.verdicts[0].support);
}

TEST_CASE("R_s: an object through a board collides, one resting on it does not", "[eval][shelf]") {
  // Through the middle board (y 0.5..0.52).
  const Mesh through = testmesh::box({-0.1f, 0.45f, -0.05f}, {0.f, 0.6f, 0.05f});
  // On the middle board, sunk 5 mm into it: less than the 12 mm intrusion margin.
  const Mesh resting = testmesh::box({0.1f, 0.515f, -0.05f}, {0.2f, 0.65f, 0.05f});
  CHECK(evaluateShelf({through}).R_s == 1.0);
  ShelfMetrics m = evaluateShelf({resting});
  CHECK(m.R_s == 0.0);
  CHECK(m.R_f == 0.0);  // 5 mm below the board top is not floating
  CHECK(evaluateShelf({through, resting}).R_s == 0.5);
  // Without the margin the sunk one collides too.
  ShelfMetricOptions strict;
  strict.intrusion_margin = 0.f;
  CHECK(evaluateShelf({resting}, strict).R_s == 1.0);
}

TEST_CASE("shelf R_o: a spill through the opening is benign, through a side it is not", "[eval][shelf]") {
  const Mesh inside = testmesh::box({-0.1f, 0.12f, -0.1f}, {0.f, 0.2f, 0.f});
  // z up to 0.35 (the opening is at 0.2 + 0.012), within the aperture in x and y.
  const Mesh front_spill = testmesh::box({0.1f, 0.12f, 0.05f}, {0.2f, 0.2f, 0.35f});
  // x up to 0.6: beyond the side face (0.5 + 0.036).
  const Mesh side = testmesh::box({0.4f, 0.12f, -0.05f}, {0.6f, 0.2f, 0.05f});
  // Within the side tolerance (voxel centres up to x 0.53 < 0.536) but leaving through
  // the front beside the aperture (x > 0.5): not benign.
  const Mesh front_corner = testmesh::box({0.44f, 0.3f, 0.1f}, {0.52f, 0.4f, 0.3f});
  const ShelfMetrics m = evaluateShelf({inside, front_spill, side, front_corner});
  CHECK_FALSE(m.verdicts[0].out);
  CHECK(m.verdicts[0].voxels_out == 0);
  CHECK_FALSE(m.verdicts[1].out);
  CHECK(m.verdicts[1].spill);
  CHECK(m.verdicts[1].voxels_out > 0);
  CHECK(m.verdicts[2].out);
  CHECK(m.verdicts[3].out);
  CHECK(m.R_o == Approx(0.5));
  CHECK(m.contained == 2);
  // Without the corner's front part it stays in.
  const Mesh corner_inside = testmesh::box({0.44f, 0.3f, 0.f}, {0.52f, 0.4f, 0.1f});
  CHECK(evaluateShelf({corner_inside}).R_o == 0.0);
}

TEST_CASE("shelf I_p and OR count only the contained objects", "[eval][shelf]") {
  // Two coinciding cubes inside, two coinciding cubes through the side.
  const Mesh in = testmesh::box({-0.3f, 0.12f, -0.1f}, {-0.2f, 0.22f, 0.f});
  const Mesh out = testmesh::box({0.45f, 0.6f, -0.1f}, {0.65f, 0.7f, 0.f});
  const ShelfMetrics m = evaluateShelf({in, in, out, out});
  CHECK(m.R_o == Approx(0.5));
  CHECK(m.contained == 2);
  CHECK(m.I_p == Approx(1.0));                 // one pair, fully overlapping
  CHECK(m.OR == Approx(1.0).epsilon(1e-6));    // v / (2v - v)
  // Over all four it would have been I_p = 2/6.
  const CollisionMetrics all = collisionMetrics(solidVoxelSets({in, in, out, out}, kPitch, 1));
  CHECK(all.I_p == Approx(2.0 / 6.0));
}

TEST_CASE("shelf frame: a yawed shelf is measured in its own axes", "[eval][shelf]") {
  // The test shelf turned by 90° (opening towards +X in the room) and moved to x = 2.
  ShelfGeometry s = testShelf();
  s.volume.angle = static_cast<float>(M_PI / 2);
  s.volume.position.x = 2.f;
  const glm::mat4 to_room = glm::inverse(shelfFrameMatrix(s.volume));
  s.mesh.transform(to_room);
  // A box spilling through the opening in the shelf frame (z up to 0.35).
  Mesh spill = testmesh::box({0.1f, 0.1f, 0.05f}, {0.2f, 0.2f, 0.35f});
  spill.transform(to_room);
  CHECK(spill.bounds().hi.x == Approx(2.35f));  // the opening faces +X
  const std::vector<Mesh> objs{spill};
  const ShelfMetrics m = shelfMetrics(s, objs, solidVoxelSets(objs, kPitch, 1), Lattice{kPitch, glm::vec3(0.f)});
  CHECK(m.R_o == 0.0);
  CHECK(m.verdicts[0].spill);
  CHECK(m.R_f == 0.0);  // standing on the plinth
  CHECK(m.R_s == 0.0);
}
