// Object boxes calibrated against the true object, CAD fitted to its voxels,
// and the bounded final settle.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "test_boxes.h"
#include "test_stand_in_generator.h"
#include "voxscene/eval/geometry_metrics.h"
#include "voxscene/eval/gt_metrics.h"
#include "voxscene/generate/generator.h"
#include "voxscene/io/class_table.h"
#include "voxscene/layout/box_solver.h"
#include "voxscene/retrieve/anchor_trust.h"
#include "voxscene/retrieve/settle.h"
#include "voxscene/retrieve/voxel_fit.h"
#include "voxscene/voxel/room_voxelizer.h"
#include "voxscene/voxel/solid_voxels.h"
#include "voxscene/voxel/voxelizer.h"

using namespace voxscene;

namespace {

using testbox::box;

// A floor wide enough for every grid of these tests.
const Polygon2 kFloor = {{-5.f, -5.f}, {5.f, -5.f}, {5.f, 5.f}, {-5.f, 5.f}};

// A stand-in for the LDM that "generates" what the voxelizer makes of the target's box
// mesh: every block voxel whose centre lies within the surface band of the box (the
// training targets look like this), so a calibrated box conversion returns the anchor.
class BandedBoxGenerator : public testing::StandInGenerator {
 public:
  ObjectSample sample(const LocalBlock& block, const ClassBox& target, const std::vector<ClassBox>&,
                      std::uint64_t) const override {
    const float band = cfg_.voxel.surface_band * voxelSize();
    return markTarget(block, [&](glm::vec3 p, glm::ivec3, std::uint8_t state) {
      const glm::vec3 d = glm::max(glm::abs(p) - target.box.size, glm::vec3(0.f));
      return glm::length(d) <= band && state == kBlockFree;
    });
  }
};

AnchorScene roomWith(std::vector<Box> objects) { return testing::squareBedroom("fit", 2.f, std::move(objects)); }

// Each object's mesh as its settle move leaves it.
std::vector<Mesh> settledMeshes(const std::vector<SettleObject>& objs, const std::vector<SettleMove>& moves) {
  std::vector<Mesh> out;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    Mesh m = objs[i].mesh;
    m.transform(moves[i].matrix(objs[i].box));
    out.push_back(std::move(m));
  }
  return out;
}

// A grid of `dims` voxels at lattice origin 0 with the given ids set.
InstanceGrid emptyGrid(float s, glm::ivec3 lo, glm::ivec3 dims) {
  return InstanceGrid(Lattice{s, glm::vec3(0.f)}, lo, dims);
}

}  // namespace

TEST_CASE("calibration: a cube anchor gives a box of the cube's size", "[fit]") {
  const BandedBoxGenerator gen;
  const float s = gen.voxelSize();
  // Off-lattice centres and sizes: the conversion must not rely on alignment.
  for (const glm::vec3 half : {glm::vec3(0.3f), glm::vec3(0.23f, 0.27f, 0.41f), glm::vec3(0.6f, 0.35f, 0.9f)}) {
    const Box cube = box("nightstand", {0.31f, half.y + 0.2f, -0.17f}, half);  // hangs: no floor rule
    const GeneratedScene g = generateScene(roomWith({cube}), gen, {});
    REQUIRE(g.placed == 1);
    const Box b = g.result.objects[0].box.value();
    for (int a = 0; a < 3; ++a) {
      CHECK(std::abs(b.size[a] - half[a]) <= 0.5f * s);
      CHECK(std::abs(b.position[a] - cube.position[a]) <= 0.5f * s);
    }
  }
}

TEST_CASE("fit: a model stretched one voxel too far per side shrinks back onto its voxels", "[fit]") {
  const float s = 0.075f;
  const Box truth = box("nightstand", {0.02f, 0.3f, -0.04f}, {0.25f, 0.3f, 0.2f});
  const Mesh cube = boxMesh(box("", {0.f, 0.5f, 0.f}, {0.5f, 0.5f, 0.5f}));  // raw model: a 1 m cube
  Mesh placed_truth = boxMesh(truth);
  VoxelizeOptions vox;
  const OccupancyGrid occ = voxelizeMesh(placed_truth, Lattice{s, glm::vec3(0.f)}, vox);
  InstanceGrid grid = emptyGrid(s, {-20, -2, -20}, {40, 20, 40});
  grid.writeExclusive(occ, 1, 0);
  const FineSolid solid(cube, s, vox);
  Box grown = truth;
  grown.size += glm::vec3(s);
  grown.position.y = grown.size.y;  // still on the floor
  const VoxelFit f = fitToVoxels(solid, {0.f, 0.5f, 0.f}, glm::vec3(0.5f), grid, 1, grown, vox.surface_band, kFloor);
  CHECK(f.iou > f.initial_iou);
  CHECK(f.iou > 0.9);
  for (int a = 0; a < 3; ++a) CHECK(std::abs(f.box.size[a] - truth.size[a]) <= 0.5f * s);
  CHECK(f.box.position.y - f.box.size.y == Approx(0.f).margin(1e-4));  // the bottom stays on the floor
}

TEST_CASE("fit: a model fitted into an L-shaped voxel set does not cover the notch", "[fit]") {
  const float s = 0.075f;
  InstanceGrid grid = emptyGrid(s, {-2, -2, -2}, {20, 12, 20});
  // Object 1: an 8 x 4 x 8 block without its (+x, +z) 4 x 4 x 4 quarter; the notch and
  // beyond (and higher) belong to object 2.
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 8; ++x) grid.set({x, y, z}, (x >= 4 && z >= 4) ? 2 : 1, 0);
  for (int z = 4; z < 11; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 4; x < 11; ++x) grid.set({x, y, z}, 2, 0);
  const Mesh cube = boxMesh(box("", {0.f, 0.5f, 0.f}, {0.5f, 0.5f, 0.5f}));
  const FineSolid solid(cube, s, VoxelizeOptions{});
  // Stretched to the voxels' bounding box (the paper): it fills the notch.
  const Box bbox = box("desk", {4 * s, 2 * s, 4 * s}, {4 * s - 0.37f * s, 2 * s - 0.37f * s, 4 * s - 0.37f * s});
  const VoxelFit f = fitToVoxels(solid, {0.f, 0.5f, 0.f}, glm::vec3(0.5f), grid, 1, bbox, 0.87f, kFloor);
  CHECK(f.collisions == 0);
  // The fitted box leaves the notch's interior: its far corner does not reach the centres
  // of the voxels at x, z index 5 (the first the other object surrounds).
  const float notch = 5.5f * s;
  const bool covers = f.box.position.x + f.box.size.x > notch && f.box.position.z + f.box.size.z > notch;
  CHECK_FALSE(covers);
  CHECK(f.iou > 0.5);
}

TEST_CASE("settle: two overlapping cubes end apart, within the bound", "[settle]") {
  const Box a = box("cabinet", {0.f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f});
  const Box b = box("cabinet", {0.46f, 0.25f, 0.03f}, {0.25f, 0.25f, 0.25f});  // 4 cm into a
  const Polygon2 floor = {{-2.f, -2.f}, {2.f, -2.f}, {2.f, 2.f}, {-2.f, 2.f}};
  SettleOptions opt;
  opt.contact_ok = false;  // apart: not even the surface layers of the solids meet
  std::vector<SettleObject> objs = {{boxMesh(a), a}, {boxMesh(b), b}};
  const auto before = solidVoxelSets({objs[0].mesh, objs[1].mesh}, opt.pitch, 1);
  REQUIRE(intersectionCount(before[0], before[1]) > 0);
  const auto moves = settleObjects(objs, floor, {}, opt);
  REQUIRE(moves.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(glm::length(moves[i].translation) <= opt.max_move + 1e-5f);
    CHECK(moves[i].translation.y == 0.f);
    for (int k = 0; k < 3; ++k) CHECK(moves[i].scale[k] >= 1.f - opt.max_shrink - 1e-6f);
  }
  const std::vector<Mesh> after = settledMeshes(objs, moves);
  CHECK(moves[0].cost_before > 0);
  CHECK(moves[0].cost_after + moves[1].cost_after == 0);
  // Both give way (a step a round each), not one alone.
  CHECK(moves[0].translation.x < 0.f);
  CHECK(moves[1].translation.x > 0.f);
  const auto solids = solidVoxelSets(after, opt.pitch, 1);
  CHECK(intersectionCount(solids[0], solids[1]) == 0);
}

TEST_CASE("settle: no object moves further than the bound, however deep the collision", "[settle]") {
  const Box a = box("wardrobe", {0.f, 0.5f, 0.f}, {0.5f, 0.5f, 0.3f});
  const Box b = box("wardrobe", {0.5f, 0.5f, 0.f}, {0.5f, 0.5f, 0.3f});  // half inside a
  SettleOptions opt;
  opt.max_move = 0.04f;
  opt.max_shrink = 0.02f;
  const std::vector<SettleObject> objs = {{boxMesh(a), a}, {boxMesh(b), b}};
  const auto moves = settleObjects(objs, {}, {}, opt);
  for (const auto& m : moves) {
    CHECK(glm::length(m.translation) <= opt.max_move + 1e-5f);
    for (int k = 0; k < 3; ++k) CHECK(m.scale[k] >= 1.f - opt.max_shrink - 1e-6f);
  }
  CHECK(moves[0].cost_after + moves[1].cost_after < moves[0].cost_before + moves[1].cost_before);
}

TEST_CASE("settle: an object through a wall comes back inside the floor, lamps never drop", "[settle]") {
  const Polygon2 floor = {{-1.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {-1.f, 1.f}};
  const Box a = box("wardrobe", {0.72f, 0.5f, 0.f}, {0.3f, 0.5f, 0.3f});  // 2 cm through x = 1
  const Box lamp = box("pendant_lamp", {0.7f, 2.2f, 0.f}, {0.2f, 0.1f, 0.2f});
  const std::vector<SettleObject> objs = {{boxMesh(a), a}, {boxMesh(lamp), lamp}};
  const auto moves = settleObjects(objs, floor, {}, SettleOptions{});
  CHECK(moves[0].cost_before > 0);
  CHECK(moves[0].cost_after == 0);
  CHECK(moves[1].translation == glm::vec3(0.f));  // nothing to settle: it stays
  CHECK(moves[1].scale == glm::vec3(1.f));
  Mesh m = objs[0].mesh;
  m.transform(moves[0].matrix(a));
  const auto solids = solidVoxelSets({m}, 0.02f, 1);
  const FloorMetrics fm = floorMetrics(solids, Lattice{0.02f, glm::vec3(0.f)}, floor, 0.02f);
  CHECK(fm.R_o == 0.0);
  CHECK(m.bounds().lo.y == Approx(0.f).margin(1e-4));  // still on the floor
}

TEST_CASE("fit: anchor first keeps a free anchor's box, shifts a colliding one, keeps the planner's size", "[fit]") {
  const float s = 0.075f;
  const Mesh cube = boxMesh(box("", {0.f, 0.5f, 0.f}, {0.5f, 0.5f, 0.5f}));
  const FineSolid solid(cube, s, VoxelizeOptions{});
  InstanceGrid grid = emptyGrid(s, {-20, -2, -20}, {40, 20, 40});
  // Object 1's voxels: a cube of 6 voxels a side on the floor at x in [0, 6s).
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x) grid.set({x, y, z}, 1, 0);
  // Object 2 fills x in [-8s, -1s): the anchor below reaches 3 voxels into it.
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = -8; x < -1; ++x) grid.set({x, y, z}, 2, 0);
  const Box voxel_box = box("cabinet", {3 * s, 3 * s, 3 * s}, {2.6f * s, 3 * s, 2.6f * s});
  // A free anchor, off the voxels by a voxel: kept as it is (on the floor).
  const Box free_anchor = box("cabinet", {4 * s, 3 * s, 3 * s}, {2.5f * s, 3 * s, 2.5f * s});
  const VoxelFit kept =
      fitToVoxels(solid, {0.f, 0.5f, 0.f}, glm::vec3(0.5f), grid, 1, voxel_box, 0.87f, kFloor, {}, &free_anchor);
  CHECK(kept.placement == FitPlacement::kAnchor);
  CHECK(kept.box.position == free_anchor.position);
  CHECK(kept.box.size == free_anchor.size);
  // An anchor 3 voxels deep in object 2: shifted out of its interior (or fitted to the
  // voxels), free of object 2.
  const Box bad_anchor = box("cabinet", {-1 * s, 3 * s, 3 * s}, {3 * s, 3 * s, 3 * s});
  const VoxelFit moved =
      fitToVoxels(solid, {0.f, 0.5f, 0.f}, glm::vec3(0.5f), grid, 1, voxel_box, 0.87f, kFloor, {}, &bad_anchor);
  CHECK(moved.placement != FitPlacement::kAnchor);
  CHECK(moved.collisions == 0);
  CHECK(moved.box.position.x - moved.box.size.x > -3.f * s);  // was -4 s; object 2's interior ends at -2.5 s
  CHECK(glm::length(moved.box.position - bad_anchor.position) <= 0.15f + 1e-4f);
  // An anchor so wide that no shift within reach frees it: its box, the planner's size,
  // goes where it best matches the voxels, collisions and all (the passes at the CAD
  // solids see to those); it is not shrunk onto the voxels.
  VoxelFitOptions near;
  near.anchor_reach = s;
  const Box wide_anchor = box("cabinet", {3 * s, 3 * s, 3 * s}, {9 * s, 3 * s, 3 * s});
  const VoxelFit wide =
      fitToVoxels(solid, {0.f, 0.5f, 0.f}, glm::vec3(0.5f), grid, 1, voxel_box, 0.87f, kFloor, near, &wide_anchor);
  CHECK(wide.placement == FitPlacement::kAnchorSizeAtVoxels);
  CHECK(wide.collisions > 0);
  CHECK(wide.box.size == wide_anchor.size);
  CHECK(std::abs(wide.box.position.x - voxel_box.position.x) <= s + 1e-5f);
}

TEST_CASE("last resort: two cubes that no move may part both shrink in x/z, as little as frees them", "[settle]") {
  const Box a = box("cabinet", {0.f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f});
  const Box b = box("cabinet", {0.44f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f});  // 6 cm into a
  const Box c = box("cabinet", {1.5f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f});   // free
  const SettleOptions opt = lastResortOptions(SettleOptions{}, 1.f / 3.f);
  CHECK(opt.max_move == 0.f);
  CHECK(opt.shrink_levels >= 6);  // steps no coarser than the settle's 5 %
  const std::vector<SettleObject> objs = {{boxMesh(a), a}, {boxMesh(b), b}, {boxMesh(c), c}};
  const auto moves = settleObjects(objs, {}, {}, opt);
  for (std::size_t i = 0; i < objs.size(); ++i) {
    CHECK(moves[i].translation == glm::vec3(0.f));
    CHECK(moves[i].scale.y == 1.f);
    CHECK(moves[i].scale.x >= 1.f - 1.f / 3.f - 1e-6f);
  }
  const std::vector<Mesh> after = settledMeshes(objs, moves);
  CHECK(moves[0].cost_before > 0);
  CHECK(moves[0].cost_after + moves[1].cost_after == 0);
  // Both give way, alike, a level at a time: neither takes the whole shrink, and neither
  // goes near the bound.
  CHECK(moves[0].scale.x < 1.f);
  CHECK(moves[0].scale.x == moves[1].scale.x);
  CHECK(moves[0].scale.x > 0.8f);
  CHECK(moves[0].scale.z == 1.f);           // the collision is in x: z is left alone
  CHECK(moves[2].scale == glm::vec3(1.f));  // nothing to free
  // The evaluation's solids of the shrunk meshes, voxelised anew (the settle maps its
  // voxels, whose surface band shrinks with them), still share a surface layer each:
  // half of what they shared before.
  const auto before = solidVoxelSets({objs[0].mesh, objs[1].mesh}, opt.pitch, 1);
  const auto solids = solidVoxelSets(after, opt.pitch, 1);
  CHECK(intersectionCount(solids[0], solids[1]) * 2 < intersectionCount(before[0], before[1]));
}

TEST_CASE("last resort move: a post through a table's top goes out from under it, the table stays", "[settle]") {
  // A table's top 4 cm thick, 1 m x 0.6 m, and a chair's back post 4 cm thick through
  // it, 6 cm in from its edge: a step a round frees nothing until the post is out.
  const Box top = box("dining_table", {0.f, 0.72f, 0.f}, {0.5f, 0.02f, 0.3f});
  const Box post = box("dining_chair", {0.44f, 0.4f, 0.f}, {0.02f, 0.4f, 0.2f});
  std::vector<SettleObject> objs = {{boxMesh(top), top}, {boxMesh(post), post}};
  const float reach = 0.225f;  // E = 3 layout voxels of 7.5 cm
  SettleOptions stepwise = SettleOptions{};
  stepwise.max_move = reach;
  stepwise.max_shrink = 0.f;
  stepwise.max_turn_deg = 0.f;
  const auto steps = settleObjects(objs, kFloor, {}, stepwise);
  CHECK(steps[1].cost_before > 0);
  CHECK(steps[1].cost_after == steps[1].cost_before);  // the plateau: no step lowers it

  const SettleOptions opt = lastResortMoveOptions(SettleOptions{}, reach, objs.size());
  CHECK(opt.jumps);
  CHECK(opt.max_shrink == 0.f);
  const auto moves = settleObjects(objs, kFloor, {}, opt);
  // Both may move, and each would have to go as far (the overlap is 6 cm in x): the
  // smaller gives way, the whole way at once, and the table stays.
  CHECK(moves[0].translation == glm::vec3(0.f));
  CHECK(moves[1].translation.x > 0.06f);
  CHECK(glm::length(moves[1].translation) <= reach + 1e-5f);
  CHECK(moves[1].translation.x < 0.15f);  // the nearest free place (solids grow by their band), not the bound
  CHECK(moves[1].scale == glm::vec3(1.f));
  CHECK(moves[0].cost_after + moves[1].cost_after == 0);
  // An object held at its place (max_move 0) is not moved: the other goes instead.
  objs[1].max_move = 0.f;
  const auto held = settleObjects(objs, kFloor, {}, opt);
  CHECK(held[1].translation == glm::vec3(0.f));
  CHECK(held[0].translation.x < -0.06f);
  CHECK(held[0].cost_after == 0);
}

TEST_CASE("separation: a deep collision is parted at its depth, never to a place that still collides", "[settle]") {
  // A coffee table 1 m x 0.5 m, 45 cm high, and a loveseat pulled 30 cm into it in x.
  const Box table = box("coffee_table", {0.f, 0.225f, 0.f}, {0.5f, 0.225f, 0.25f});
  const Box seat = box("loveseat", {0.9f, 0.4f, 0.f}, {0.7f, 0.4f, 0.45f});
  std::vector<SettleObject> objs = {{boxMesh(table), table}, {boxMesh(seat), seat}};
  const float pitch = 0.02f;
  // The overlap is 30 cm along x (and 70 cm along z): parted along x, by about the
  // overlap plus the solids' surface band.
  const std::vector<CollisionDepth> depth = collisionDepths(objs, kFloor, {}, pitch, 0.01f);
  REQUIRE(depth.size() == 2);
  CHECK(depth[0].deepest >= 0.30f);
  CHECK(depth[0].deepest <= 0.30f + 2 * pitch + 1e-4f);
  CHECK(depth[0].clear == Approx(depth[0].deepest));  // one partner
  CHECK(depth[1].deepest == Approx(depth[0].deepest));
  // The same pair 4 cm apart collides with nothing; a box poking 12 cm through a wall
  // (the floor's edge at x = 5) is that deep.
  std::vector<SettleObject> apart = objs;
  const Box away = box("loveseat", {1.24f, 0.4f, 0.f}, {0.7f, 0.4f, 0.45f});
  apart[1] = {boxMesh(away), away};
  for (const CollisionDepth& d : collisionDepths(apart, kFloor, {}, pitch, 0.01f)) {
    CHECK(d.deepest == 0.f);
    CHECK(d.clear == 0.f);
  }
  const Box through = box("cabinet", {4.9f, 0.4f, 0.f}, {0.22f, 0.4f, 0.2f});
  const std::vector<CollisionDepth> wall = collisionDepths({{boxMesh(through), through}}, kFloor, {}, pitch, 0.01f);
  CHECK(wall[0].deepest >= 0.11f);
  CHECK(wall[0].deepest <= 0.12f + 2 * pitch);
  // A table deep in two: in x it would leave one and enter the other's way; freeing it
  // of both takes the way past both, longer than either alone.
  const Box left = box("armchair", {-0.8f, 0.4f, 0.f}, {0.4f, 0.4f, 0.4f});
  const Box wide = box("sofa", {0.f, 0.4f, 0.6f}, {1.2f, 0.4f, 0.4f});
  const std::vector<CollisionDepth> two =
      collisionDepths({{boxMesh(table), table}, {boxMesh(left), left}, {boxMesh(wide), wide}}, kFloor, {}, pitch,
                      0.01f);
  CHECK(two[0].deepest >= 0.1f);  // 10 cm into the armchair in x, 5 cm into the sofa in z
  CHECK(two[0].deepest <= 0.1f + 2 * pitch + 1e-4f);
  // The shortest way out of both: in -z past the armchair's 40 cm (+x stays in the sofa).
  CHECK(two[0].clear >= 0.65f);
  CHECK(two[0].clear <= 0.65f + 2 * pitch + 1e-4f);

  // Each may move as far as its depth (the caller's bound): the smaller, the table,
  // goes the whole way to the nearest free place and the loveseat stays.
  for (std::size_t k = 0; k < objs.size(); ++k) objs[k].max_move = depth[k].clear + pitch;
  const SettleOptions opt = separationOptions(SettleOptions{}, depth[0].clear + pitch, objs.size());
  CHECK(opt.jumps);
  CHECK(opt.free_only);
  const auto moves = settleObjects(objs, kFloor, {}, opt);
  CHECK(moves[1].translation == glm::vec3(0.f));
  CHECK(moves[0].translation.x < -0.29f);
  CHECK(glm::length(moves[0].translation) <= depth[0].clear + pitch + 1e-5f);
  CHECK(moves[0].cost_after + moves[1].cost_after == 0);
  // Two such pairs, 3 m apart, on a board whose surface each solid's meets wherever it
  // stands (as a shelf item's meets its board): both are parted; one freed where it
  // stands once the other moved does not hold the rounds.
  std::vector<SettleObject> pairs = objs;
  for (std::size_t k = 0; k < 2; ++k) {
    Box b = objs[k].box;
    b.position.z += 3.f;
    pairs.push_back({boxMesh(b), b});
    pairs.back().max_move = objs[k].max_move;
  }
  const std::vector<Mesh> board = {boxMesh(box("board", {0.f, -0.01f, 0.f}, {4.9f, 0.01f, 4.9f}))};
  const auto both =
      settleObjects(pairs, kFloor, board, separationOptions(SettleOptions{}, depth[0].clear + pitch, 4));
  CHECK(both[0].translation.x < -0.29f);
  CHECK(both[2].translation.x < -0.29f);
  CHECK(both[1].translation == glm::vec3(0.f));
  CHECK(both[3].translation == glm::vec3(0.f));
  // Where no free place lies within the bound, nothing moves (free_only): not to a place
  // of fewer collisions.
  for (SettleObject& o : objs) o.max_move = 0.15f;
  const auto bounded = settleObjects(objs, kFloor, {}, separationOptions(SettleOptions{}, 0.15f, objs.size()));
  CHECK(bounded[0].translation == glm::vec3(0.f));
  CHECK(bounded[1].translation == glm::vec3(0.f));
  CHECK(bounded[0].cost_after == bounded[0].cost_before);
}

TEST_CASE("separation: a shallow collision whose way out is blocked is parted beside it, within its reach", "[settle]") {
  // A cabinet 1.2 m x 0.5 m whose corner is 6 cm into a bed in z (well within E: the
  // bounded passes' reach), and a wardrobe 6 cm behind the cabinet: the shortest way out
  // (+z, the depth) runs into the wardrobe, so the nearest free place is past the bed's
  // side, in x.
  const float pitch = 0.02f;
  const Box bed = box("double_bed", {0.f, 0.3f, 0.f}, {0.8f, 0.3f, 1.f});
  const Box cabinet = box("cabinet", {1.26f, 0.4f, 1.19f}, {0.6f, 0.4f, 0.25f});
  const Box wardrobe = box("wardrobe", {0.8f, 1.f, 1.8f}, {1.f, 1.f, 0.3f});
  std::vector<SettleObject> objs = {{boxMesh(bed), bed}, {boxMesh(cabinet), cabinet}, {boxMesh(wardrobe), wardrobe}};
  const std::vector<CollisionDepth> depth = collisionDepths(objs, kFloor, {}, pitch, 0.01f);
  REQUIRE(depth[1].deepest > 0.f);
  CHECK(depth[1].deepest < 0.15f);  // shallow
  CHECK(depth[2].deepest == 0.f);    // the wardrobe collides with nothing
  // A reach of the way out and a pitch finds no free place; separationReach does.
  objs[0].max_move = objs[2].max_move = 0.f;
  objs[1].max_move = depth[1].clear + pitch;
  const auto short_reach = settleObjects(objs, kFloor, {}, separationOptions(SettleOptions{}, objs[1].max_move, 3));
  CHECK(short_reach[1].translation == glm::vec3(0.f));
  objs[1].max_move = separationReach(depth[1], pitch);
  CHECK(objs[1].max_move == Approx(2.f * depth[1].clear + pitch));  // one partner: its way out, twice
  // One voxel into a wall and a chair, with the way out of both across the room: the
  // reach stays at four times the depth.
  CHECK(separationReach(CollisionDepth{0.02f, 1.28f}, pitch) == Approx(4.f * 0.02f + pitch));
  const auto moves = settleObjects(objs, kFloor, {}, separationOptions(SettleOptions{}, objs[1].max_move, 3));
  CHECK(moves[1].cost_after == 0);
  CHECK(moves[1].translation.x > 0.f);  // out past the bed's side, beside the wardrobe's
  CHECK(glm::length(moves[1].translation) <= objs[1].max_move + 1e-5f);
}

TEST_CASE("support: an item sunk into a board rises onto it, one above it drops onto it, one inside it onto its top",
          "[fit]") {
  // A board 2 cm thick, top at y = 0.30, 1 m x 0.4 m.
  const Mesh board = boxMesh(box("board", {0.f, 0.29f, 0.f}, {0.5f, 0.01f, 0.2f}));
  const std::vector<const Mesh*> boards{&board};
  const glm::vec3 half(0.05f);
  Box sunk = box("cup", {0.1f, 0.33f, 0.f}, half);  // bottom 2 cm into the board
  CHECK(standOnSupport(sunk, boards));
  CHECK(sunk.position.y - sunk.size.y == Approx(0.30f).margin(1e-5));
  CHECK(sunk.size == half);
  Box floating = box("cup", {-0.2f, 0.38f, 0.1f}, half);  // 3 cm above it
  CHECK(standOnSupport(floating, boards));
  CHECK(floating.position.y - floating.size.y == Approx(0.30f).margin(1e-5));
  Box high = box("cup", {0.f, 0.60f, 0.f}, half);  // 25 cm above: it falls
  CHECK(standOnSupport(high, boards));
  CHECK(high.position.y - high.size.y == Approx(0.30f).margin(1e-5));
  Box under = box("cup", {0.f, 0.20f, 0.f}, half);  // below the board: nothing under it
  CHECK_FALSE(standOnSupport(under, boards));
  CHECK(under.position.y == 0.20f);
  Box plate = box("plate", {0.3f, 0.297f, 0.f}, {0.1f, 0.005f, 0.1f});  // centre inside the board
  CHECK(standOnSupport(plate, boards));
  CHECK(plate.position.y - plate.size.y == Approx(0.30f).margin(1e-5));  // on its top, not its underside
  CHECK(supportHeight(boards, {0.3f, 0.f}, 0.297f) == Approx(0.28f));    // the evaluation's support: unchanged
  Box beside = box("cup", {0.8f, 0.33f, 0.f}, half);  // nothing under its centre
  CHECK_FALSE(standOnSupport(beside, boards));
  CHECK(beside.position.y == 0.33f);
}

TEST_CASE("settle: furniture standing flush gets a pitch of air, both giving way, contact_ok leaves it", "[settle]") {
  const Box a = box("nightstand", {0.f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f});
  const Box b = box("double_bed", {1.25f, 0.25f, 0.f}, {1.f, 0.25f, 1.f});  // touching a's +x side
  const std::vector<SettleObject> objs = {{boxMesh(a), a}, {boxMesh(b), b}};
  const auto solids = solidVoxelSets({objs[0].mesh, objs[1].mesh}, 0.02f, 1);
  REQUIRE(intersectionCount(solids[0], solids[1]) > 0);  // the evaluation's solids share their surface layers
  // By default the shared voxels are a collision (the evaluation counts them): the two
  // part by a step along x, and share nothing after.
  const auto moves = settleObjects(objs, {}, {}, SettleOptions{});
  CHECK(moves[0].cost_before > 0);
  CHECK(moves[0].translation.x <= 0.f);
  CHECK(moves[1].translation.x >= 0.f);
  CHECK(moves[1].translation.x - moves[0].translation.x > 0.f);
  for (std::size_t i = 0; i < 2; ++i) CHECK(glm::length(moves[i].translation) <= 0.02f + 1e-5f);
  const auto parted = solidVoxelSets(settledMeshes(objs, moves), 0.02f, 1);
  CHECK(intersectionCount(parted[0], parted[1]) == 0);
  // With contact_ok only cores collide: flush is left alone, 3 cm deep is settled.
  SettleOptions contact;
  contact.contact_ok = true;
  for (const auto& m : settleObjects(objs, {}, {}, contact)) {
    CHECK(m.cost_before == 0);
    CHECK(m.translation == glm::vec3(0.f));
    CHECK(m.scale == glm::vec3(1.f));
  }
  Box c = a;
  c.position.x += 0.03f;
  const auto deep = settleObjects({{boxMesh(c), c}, {boxMesh(b), b}}, {}, {}, contact);
  CHECK(deep[0].cost_before + deep[1].cost_before > 0);
  CHECK(deep[0].cost_after + deep[1].cost_after == 0);
}

TEST_CASE("settle: a yaw a few degrees off a wall is squared with it instead of moving away", "[settle]") {
  const Polygon2 floor = {{-2.f, -2.f}, {2.f, -2.f}, {2.f, 2.f}, {-2.f, 2.f}};
  // A sofa 2 m long, its back 1 cm from the wall x = 2, turned 4 degrees: its corners
  // reach ~6 cm through the wall.
  Box sofa = box("sofa", {1.55f, 0.4f, 0.f}, {0.44f, 0.4f, 1.f});
  sofa.angle = 4.f * static_cast<float>(M_PI / 180.0);
  const auto moves = settleObjects({{boxMesh(sofa), sofa}}, floor, {}, SettleOptions{});
  REQUIRE(moves.size() == 1);
  CHECK(moves[0].cost_before > 0);
  CHECK(moves[0].cost_after == 0);
  CHECK(std::abs(moves[0].yaw + sofa.angle) < 1e-4f);  // square with the walls
  CHECK(glm::length(moves[0].translation) <= 0.02f + 1e-5f);
  // Without turns it has to move away from the wall by the corner's reach.
  SettleOptions no_turn;
  no_turn.max_turn_deg = 0.f;
  const auto away = settleObjects({{boxMesh(sofa), sofa}}, floor, {}, no_turn);
  CHECK(away[0].yaw == 0.f);
  CHECK(away[0].translation.x < -0.03f);
  // The turned placement keeps the object on the floor, inside it.
  Mesh m = boxMesh(sofa);
  m.transform(moves[0].matrix(sofa));
  const FloorMetrics fm = floorMetrics(solidVoxelSets({m}, 0.02f, 1), Lattice{0.02f, glm::vec3(0.f)}, floor, 0.02f);
  CHECK(fm.R_o == 0.0);
  CHECK(m.bounds().lo.y == Approx(0.f).margin(1e-4));
}

TEST_CASE("settle: an object shifted off its anchor goes back where the others leave room", "[settle]") {
  const Polygon2 floor = {{-2.f, -2.f}, {2.f, -2.f}, {2.f, 2.f}, {-2.f, 2.f}};
  // Placed 6 cm off its anchor in +x; nothing stops it going back.
  SettleObject o{boxMesh(box("cabinet", {0.06f, 0.3f, 0.f}, {0.3f, 0.3f, 0.3f})),
                 box("cabinet", {0.06f, 0.3f, 0.f}, {0.3f, 0.3f, 0.3f}), glm::vec2(-0.06f, 0.f)};
  const auto moves = settleObjects({o}, floor, {}, SettleOptions{});
  CHECK(moves[0].translation.x == Approx(-0.06f).margin(1e-5));
  CHECK(moves[0].translation.z == Approx(0.f).margin(1e-5));
  // A wardrobe standing where the anchor is: it comes back only as far as it is free.
  const Box w = box("wardrobe", {-0.6f, 0.5f, 0.f}, {0.3f, 0.5f, 0.3f});  // its +x face at -0.3
  o = SettleObject{boxMesh(box("cabinet", {0.06f, 0.3f, 0.f}, {0.3f, 0.3f, 0.3f})),
                   box("cabinet", {0.06f, 0.3f, 0.f}, {0.3f, 0.3f, 0.3f}), glm::vec2(-0.1f, 0.f)};
  const auto blocked = settleObjects({o, {boxMesh(w), w}}, floor, {}, SettleOptions{});
  CHECK(blocked[0].cost_after == 0);
  CHECK(blocked[0].translation.x < 0.f);
  CHECK(blocked[0].translation.x > -0.075f);
}

TEST_CASE("settle: an object's own bound holds it (0: it stays), the other gives way alone", "[settle]") {
  const Box a = box("cabinet", {0.f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f});
  const Box b = box("cabinet", {0.44f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f});  // 6 cm into a
  SettleOptions opt;
  opt.max_move = 0.15f;
  opt.max_shrink = 0.f;
  opt.rounds = 20;
  std::vector<SettleObject> objs = {{boxMesh(a), a}, {boxMesh(b), b}};
  objs[0].max_move = 0.f;
  const auto moves = settleObjects(objs, {}, {}, opt);
  CHECK(moves[0].translation == glm::vec3(0.f));
  CHECK(moves[1].translation.x >= 0.06f);
  CHECK(glm::length(moves[1].translation) <= 0.15f + 1e-5f);
  CHECK(moves[1].cost_after == 0);
}

TEST_CASE("fit: an exact anchor on a shelf's board is kept, a wall outside the floor is not entered", "[fit]") {
  const float s = 0.01f;
  const Lattice L{s, glm::vec3(0.f)};
  VoxelizeOptions vox;
  InstanceGrid grid = emptyGrid(s, {-40, -5, -40}, {80, 40, 80});
  // A 2 cm board whose top is at y = 0.06 (voxelised with its band, as a shelf's
  // structure is), a 10 cm cube standing on it (object 1).
  grid.writeExclusive(voxelizeMesh(boxMesh(box("", {0.f, 0.05f, 0.f}, {0.3f, 0.01f, 0.3f})), L, vox),
                      InstanceGrid::kStructure, 0);
  const Box truth = box("jar", {0.013f, 0.11f, -0.021f}, {0.05f, 0.05f, 0.05f});
  grid.writeExclusive(voxelizeMesh(boxMesh(truth), L, vox), 1, 0);
  const Mesh cube = boxMesh(box("", {0.f, 0.5f, 0.f}, {0.5f, 0.5f, 0.5f}));
  const FineSolid solid(cube, s, vox);
  Box voxel_box = truth;
  voxel_box.size += glm::vec3(s);
  // The shelf's floor is its footprint: the board is inside it.
  const Polygon2 footprint = {{-0.3f, -0.3f}, {0.3f, -0.3f}, {0.3f, 0.3f}, {-0.3f, 0.3f}};
  const VoxelFit on_board = fitToVoxels(solid, {0.f, 0.5f, 0.f}, glm::vec3(0.5f), grid, 1, voxel_box,
                                        vox.surface_band, footprint, {}, &truth);
  CHECK(on_board.placement == FitPlacement::kAnchor);
  CHECK(on_board.box.size == truth.size);
  // The same board as a room's wall (outside a floor that ends at x = -0.3): the anchor
  // box reaching 2 cm past that edge into it is not kept where it is.
  InstanceGrid room = emptyGrid(s, {-40, -5, -40}, {80, 40, 80});
  room.writeExclusive(voxelizeMesh(boxMesh(box("", {-0.4f, 0.3f, 0.f}, {0.1f, 0.3f, 0.3f})), L, vox),
                      InstanceGrid::kStructure, 0);
  const Box by_wall = box("jar", {-0.27f, 0.05f, 0.f}, {0.05f, 0.05f, 0.05f});
  room.writeExclusive(voxelizeMesh(boxMesh(box("", {-0.25f, 0.05f, 0.f}, {0.05f, 0.05f, 0.05f})), L, vox), 1, 0);
  Box near_wall = by_wall;
  near_wall.position.x = -0.25f;
  const Polygon2 floor = {{-0.3f, -0.3f}, {0.3f, -0.3f}, {0.3f, 0.3f}, {-0.3f, 0.3f}};
  const VoxelFit walled =
      fitToVoxels(solid, {0.f, 0.5f, 0.f}, glm::vec3(0.5f), room, 1, near_wall, vox.surface_band, floor, {}, &by_wall);
  CHECK(walled.placement != FitPlacement::kAnchor);
  CHECK(walled.box.position.x - walled.box.size.x >= -0.3f - 0.5f * s);
}

TEST_CASE("anchor shift: a box 4% too long for its niche is not moved, the settle shrinks it in", "[settle]") {
  // A wardrobe filling a niche 1 m wide (x in [0, 1]); the planner's box is 4% too long
  // and pokes 2 cm through both side walls. No move frees it; a shrink does.
  const Polygon2 niche = {{0.f, -1.f}, {1.f, -1.f}, {1.f, 1.f}, {0.f, 1.f}};
  const Box robe = box("wardrobe", {0.5f, 1.f, 0.f}, {0.52f, 1.f, 0.3f});
  const std::vector<SettleObject> objs = {{boxMesh(robe), robe}};
  const SettleOptions settle;  // the final settle's defaults
  const SettleOptions shift = anchorShiftOptions(settle, 0.15f);
  CHECK(shift.max_move == 0.15f);
  CHECK(shift.max_shrink == settle.max_shrink);
  CHECK(shift.rounds >= static_cast<int>(0.15f / settle.pitch));
  // Rigid, the shift would push it about in vain; with the settle's shrinks it stays,
  // shrunk in x (its height is kept: the shift shrinks in x/z only).
  SettleOptions rigid = shift;
  rigid.max_shrink = 0.f;
  CHECK(settleObjects(objs, niche, {}, rigid)[0].cost_after > 0);
  const SettleMove kept = settleObjects(objs, niche, {}, shift)[0];
  CHECK(kept.cost_before > 0);
  CHECK(kept.cost_after == 0);
  CHECK(glm::length(kept.translation) < 1e-6f);
  CHECK(kept.scale.x < 1.f);
  CHECK(kept.scale.x >= 1.f - settle.max_shrink - 1e-6f);
  CHECK(kept.scale.y == 1.f);
  // What the final settle may still shrink: the rest of the bound, nothing past it.
  CHECK(remainingShrink(glm::vec3(1.f), 0.05f) == Approx(0.05f));
  CHECK(remainingShrink(glm::vec3(1.f, 1.f, 0.95f), 0.05f) == Approx(0.f).margin(1e-6));
  CHECK(remainingShrink(glm::vec3(0.975f, 1.f, 1.f), 0.05f) == Approx(1.f - 0.95f / 0.975f));
  SettleObject shrunk = objs[0];
  shrunk.box = kept.applied(robe);
  shrunk.mesh = boxMesh(shrunk.box);
  // The box stands where the settled mesh does.
  Mesh moved = boxMesh(robe);
  moved.transform(kept.matrix(robe));
  CHECK(moved.bounds().lo.x == Approx(boxMesh(shrunk.box).bounds().lo.x).margin(1e-5));
  CHECK(moved.bounds().hi.x == Approx(boxMesh(shrunk.box).bounds().hi.x).margin(1e-5));
  CHECK(moved.bounds().lo.y == Approx(robe.position.y - robe.size.y).margin(1e-5));
  shrunk.max_shrink = remainingShrink(kept.scale, settle.max_shrink);
  const SettleMove fin = settleObjects({shrunk}, niche, {}, settle)[0];
  CHECK(fin.cost_before == 0);  // free as the shift left it
  CHECK(fin.translation == glm::vec3(0.f));
  CHECK(std::min({fin.scale.x, fin.scale.y, fin.scale.z}) * kept.scale.x >= 1.f - settle.max_shrink - 1e-5f);
}

TEST_CASE("anchor trust: crowding is the share of each model in another, a crowded scene starts solved", "[fit]") {
  // Boxes for models: a bed, and a table that is a top on four legs.
  const Box bed = box("double_bed", {0.f, 0.3f, 0.f}, {0.8f, 0.3f, 1.f});
  auto solidAt = [](const Box& b) { return SettleObject{boxMesh(b), b}; };
  const SettleObject bed_o = solidAt(bed);
  // A nightstand half inside the bed's side shares half its solid with it, the bed a
  // sliver of its own: crowded. Apart, nothing.
  const Box in_bed = box("nightstand", {0.8f, 0.25f, 0.f}, {0.2f, 0.25f, 0.2f});
  const Box apart = box("nightstand", {1.3f, 0.25f, 0.f}, {0.2f, 0.25f, 0.2f});
  CHECK(anchorCrowding({bed_o, solidAt(apart)}, 0.02f) == 0.0);
  const double crowded_share = anchorCrowding({bed_o, solidAt(in_bed)}, 0.02f);
  CHECK(crowded_share > 0.25);
  CHECK(crowded_share < 0.35);
  CHECK(crowded_share > AnchorTrustOptions{}.untrusted);
  // A stool tucked half under a table's top (its box half inside the table's) meets
  // nothing of the table's model: no crowding, where boxes alone would say a quarter.
  Mesh table = boxMesh(box("top", {2.5f, 0.72f, 0.f}, {0.5f, 0.03f, 0.5f}));
  for (float x : {2.05f, 2.95f})
    for (float z : {-0.45f, 0.45f}) table.append(boxMesh(box("leg", {x, 0.345f, z}, {0.03f, 0.345f, 0.03f})));
  const Box table_box = box("dining_table", {2.5f, 0.375f, 0.f}, {0.5f, 0.375f, 0.5f});
  const Box stool = box("stool", {2.1f, 0.3f, 0.f}, {0.2f, 0.3f, 0.2f});
  CHECK(anchorCrowding({SettleObject{table, table_box}, solidAt(stool)}, 0.02f) == 0.0);
  CHECK(anchorCrowding({bed_o}, 0.02f) == 0.0);

  // Starts: below `untrusted` the anchors as given; above it the box solver's
  // separation, then voxel_weight of the way to the voxels.
  const std::vector<Box> crowded = {bed, box("nightstand", {0.81f, 0.25f, 0.f}, {0.25f, 0.25f, 0.25f})};
  const std::vector<glm::vec3> voxels = {{0.1f, 0.3f, 0.1f}, {1.3f, 0.25f, 0.f}};
  const AnchorTrustOptions opt;
  const AnchorStarts kept = anchorStarts(crowded, voxels, kFloor, 0.5 * opt.untrusted, opt);
  CHECK_FALSE(kept.solved);
  CHECK(kept.voxel_weight == 0.f);
  CHECK(kept.boxes[1].position == crowded[1].position);
  AnchorScene solved;
  solved.room_type = "bedroom";
  solved.floor = kFloor;
  solved.objects = crowded;
  solveBoxes(solved);
  const AnchorStarts st = anchorStarts(crowded, voxels, kFloor, 0.3, opt);
  CHECK(st.solved);
  CHECK(st.crowding == 0.3);
  CHECK(st.voxel_weight == opt.voxel_weight);
  for (int i = 0; i < 2; ++i) {
    const glm::vec3 p = solved.objects[i].position;
    CHECK(st.boxes[i].position.x == Approx(p.x + opt.voxel_weight * (voxels[i].x - p.x)));
    CHECK(st.boxes[i].position.z == Approx(p.z + opt.voxel_weight * (voxels[i].z - p.z)));
    CHECK(st.boxes[i].position.y == crowded[i].position.y);  // height, size and yaw are the anchor's
    CHECK(st.boxes[i].size == crowded[i].size);
  }
  CHECK(st.boxes[1].position.x > crowded[1].position.x);  // the nightstand came out of the bed
  // The solver's move is bounded: with max_solver_move 5 cm (and no voxels' share) the
  // nightstand goes 5 cm the solver's way, not the more than 10 cm it needs.
  AnchorTrustOptions capped = opt;
  capped.voxel_weight = 0.f;
  capped.max_solver_move = 0.05f;
  REQUIRE(solved.objects[1].position.x - crowded[1].position.x > 0.1f);
  const AnchorStarts c = anchorStarts(crowded, voxels, kFloor, 0.3, capped);
  CHECK(c.boxes[1].position.x - crowded[1].position.x == Approx(0.05f));
  CHECK(c.boxes[1].position.z == Approx(crowded[1].position.z).margin(1e-6));
  CHECK_THROWS_AS(anchorStarts(crowded, {voxels[0]}, kFloor, 0.3, opt), ConfigError);
}

TEST_CASE("settle: with structure_contact_ok an item's surface on its board is no collision, cups part on it",
          "[settle]") {
  // A board 1 cm thick, top at y = 0.30, inside a shelf body 1 m x 0.3 m; a cup standing
  // on it, and a second cup 4 mm into the first.
  const Mesh board = boxMesh(box("board", {0.f, 0.295f, 0.f}, {0.5f, 0.005f, 0.15f}));
  const Polygon2 body = {{-0.5f, -0.15f}, {0.5f, -0.15f}, {0.5f, 0.15f}, {-0.5f, 0.15f}};
  const Box cup = box("cup", {0.f, 0.34f, 0.f}, {0.04f, 0.04f, 0.04f});
  const Box other = box("cup", {0.076f, 0.34f, 0.f}, {0.04f, 0.04f, 0.04f});
  SettleOptions opt;
  opt.pitch = 0.01f;
  opt.max_move = 0.01f;
  // Standing on the board costs the cup its whole bottom layer, which no x/z move can
  // remove; with structure_contact_ok only its core counts against the board.
  const SettleMove hard = settleObjects({{boxMesh(cup), cup}}, body, {board}, opt)[0];
  opt.structure_contact_ok = true;
  const SettleMove soft = settleObjects({{boxMesh(cup), cup}}, body, {board}, opt)[0];
  CHECK(soft.cost_before < hard.cost_before);
  CHECK(hard.cost_before - soft.cost_before >= 64);  // 8 x 8 cm: one layer of 1 cm voxels
  CHECK(soft.translation == glm::vec3(0.f));          // nothing to gain by moving: it stays
  // Two cups 4 mm into each other part, within the bound, on the board and in the body.
  const auto two = settleObjects({{boxMesh(cup), cup}, {boxMesh(other), other}}, body, {board}, opt);
  CHECK(two[0].cost_after + two[1].cost_after < two[0].cost_before + two[1].cost_before);
  CHECK(two[0].cost_after + two[1].cost_after <= 2 * soft.cost_before);  // what is left is the board's
  for (const SettleMove& m : two) {
    CHECK(glm::length(m.translation) <= opt.max_move + 1e-6f);
    CHECK(m.translation.y == 0.f);
  }
  CHECK(two[0].translation.x < 0.f);  // apart: the first to -x, the second to +x
  CHECK(two[1].translation.x > 0.f);
}

TEST_CASE("settle: with stay_supported an item is not moved off its board nor to its edge, the other gives way",
          "[settle]") {
  // A board 1 cm thick, top at y = 0.30, ending at x = 0.5; a cup whose centre is
  // `cup_x`, and a wider box beside it, 5 mm into it along x.
  const Mesh board = boxMesh(box("board", {0.f, 0.295f, 0.f}, {0.5f, 0.005f, 0.15f}));
  auto cupBesideBox = [](float cup_x, float box_x, float box_half_x) {
    const Box cup = box("cup", {cup_x, 0.34f, 0.f}, {0.04f, 0.04f, 0.04f});
    const Box wide = box("box", {box_x, 0.34f, 0.f}, {box_half_x, 0.04f, 0.04f});
    return std::vector<SettleObject>{{boxMesh(cup), cup}, {boxMesh(wide), wide}};
  };
  // The cup's centre 5 mm from the edge.
  const std::vector<SettleObject> items = cupBesideBox(0.495f, 0.37f, 0.09f);
  SettleOptions base;
  base.pitch = 0.01f;
  base.structure_contact_ok = true;
  // The last resort's move: one model a round, and of equal moves the smaller's. The cup's
  // way out is along +x, off the board; the box's along -x.
  const auto free_to_fall = settleObjects(items, kFloor, {board}, lastResortMoveOptions(base, 0.05f, 2));
  REQUIRE(free_to_fall[0].cost_before > free_to_fall[0].cost_after);
  CHECK(free_to_fall[0].translation.x > 0.f);  // the cup leaves the board
  CHECK(free_to_fall[1].translation == glm::vec3(0.f));
  base.stay_supported = true;
  const auto kept = settleObjects(items, kFloor, {board}, lastResortMoveOptions(base, 0.05f, 2));
  CHECK(kept[0].translation == glm::vec3(0.f));  // the cup stays on the board
  CHECK(kept[1].translation.x < 0.f);            // and the box gives way
  CHECK(kept[0].cost_after + kept[1].cost_after < kept[0].cost_before + kept[1].cost_before);
  // An object that stands on nothing is not held: the same pair lifted off the board.
  std::vector<SettleObject> lifted = items;
  for (SettleObject& o : lifted) {
    o.box.position.y += 0.2f;
    o.mesh = boxMesh(o.box);
  }
  const auto unheld = settleObjects(lifted, kFloor, {board}, lastResortMoveOptions(base, 0.05f, 2));
  CHECK(unheld[0].translation.x > 0.f);
  // The cup's centre 1.2 cm from the edge: its way out, a step along +x, keeps its centre
  // on the board but 2 mm from the edge, where it would tip over.
  const std::vector<SettleObject> near_edge = cupBesideBox(0.488f, 0.36f, 0.093f);
  base.stay_supported = false;
  const auto loose = settleObjects(near_edge, kFloor, {board}, lastResortMoveOptions(base, 0.05f, 2));
  REQUIRE(loose[0].cost_before > loose[0].cost_after);
  CHECK(loose[0].translation.x > 0.f);  // to the edge
  base.stay_supported = true;
  const auto firm = settleObjects(near_edge, kFloor, {board}, lastResortMoveOptions(base, 0.05f, 2));
  CHECK(firm[0].translation.x <= 0.f);  // not past a pitch from the edge
  CHECK(firm[1].translation.x < 0.f);   // the box gives way
  CHECK(firm[0].cost_after + firm[1].cost_after < firm[0].cost_before + firm[1].cost_before);
}

TEST_CASE("separation: a shelf item sunk into a panel comes out beside it, one touching a panel stays", "[settle]") {
  // A board 2 cm thick, top at y = 0.30, in a shelf body 1 m x 0.3 m, and a side panel
  // 6 cm thick (x 0.20 to 0.26) standing on it. A cup stands on the board 3 cm into the
  // panel; a second cup touches the panel's other face.
  const float pitch = 0.01f;
  const std::vector<Mesh> shelf = {boxMesh(box("board", {0.f, 0.29f, 0.f}, {0.5f, 0.01f, 0.15f})),
                                   boxMesh(box("panel", {0.23f, 0.45f, 0.f}, {0.03f, 0.15f, 0.15f}))};
  const Polygon2 body = {{-0.5f, -0.15f}, {0.5f, -0.15f}, {0.5f, 0.15f}, {-0.5f, 0.15f}};
  const Box sunk = box("cup", {0.19f, 0.34f, 0.f}, {0.04f, 0.04f, 0.04f});
  const Box touching = box("cup", {0.30f, 0.34f, 0.f}, {0.04f, 0.04f, 0.04f});
  std::vector<SettleObject> cups = {{boxMesh(sunk), sunk}, {boxMesh(touching), touching}};
  // Standing on the board and touching a panel are contact; 3 cm into one is that deep.
  const std::vector<CollisionDepth> depth = collisionDepths(cups, body, shelf, pitch, 0.01f);
  CHECK(depth[0].deepest >= 0.02f);
  CHECK(depth[0].deepest <= 0.03f + 2 * pitch + 1e-4f);
  CHECK(depth[1].deepest == 0.f);
  CHECK(collisionDepths(cups, body, {}, pitch, 0.01f)[0].deepest == 0.f);  // without the shelf: free
  // As on a shelf: only cores meet the structure, and items stay on their boards.
  SettleOptions base;
  base.pitch = pitch;
  base.structure_contact_ok = true;
  base.stay_supported = true;
  for (std::size_t k = 0; k < cups.size(); ++k) cups[k].max_move = separationReach(depth[k], pitch);
  const auto moves = settleObjects(cups, body, shelf, separationOptions(base, cups[0].max_move, cups.size()));
  CHECK(moves[0].translation.x <= -0.02f);  // out of the panel, towards the open board
  CHECK(moves[0].translation.y == 0.f);
  CHECK(glm::length(moves[0].translation) <= cups[0].max_move + 1e-5f);
  CHECK(moves[0].cost_after < moves[0].cost_before);
  CHECK(moves[1].translation == glm::vec3(0.f));  // touching is no reason to move
  std::vector<SettleObject> moved = cups;
  moved[0].mesh = settledMeshes(cups, moves)[0];
  CHECK(collisionDepths(moved, body, shelf, pitch, 0.01f)[0].deepest == 0.f);
}
