// Designer rules for shelves (M3D-Shelf style): a parametric board shelf or a catalog
// one, its bays filled with items that stand on the boards, placed in the voxel world
// (placer.h).
#include <algorithm>
#include <cmath>
#include <map>

#include "synth/placer.h"

namespace voxscene::synth {

namespace {

void appendBox(Mesh& m, glm::vec3 lo, glm::vec3 hi) {
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : faces) {
    m.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    m.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
    m.triangle_material.push_back(0);
    m.triangle_material.push_back(0);
  }
}

struct Bay {
  float y = 0;          // board top, metres (room frame)
  float clearance = 0;  // free height above it
  float x0 = 0, x1 = 0, z0 = 0, z1 = 0;  // where items may stand (room frame)
  int contact = -1;     // lattice y up to which the board's voxels may touch an item
};

// The parametric board shelf (canonical frame: centred in x/z, bottom at y = 0, open
// front +Z), every board top on the lattice; its mesh is a list of closed boxes.
std::shared_ptr<Mesh> parametricShelf(Rng& rng, float s, std::vector<Bay>& bays) {
  auto snap = [s](double v) { return static_cast<float>(std::max(1.0, std::round(v / s)) * s); };
  const float W = snap(uniformIn(rng, 0.6, 1.2)), D = snap(uniformIn(rng, 0.28, 0.4));
  const float side = s, back = s, board = s;
  const int boards = uniformIntMod(rng, 2, 5);
  const float x0 = -W / 2, x1 = W / 2, z0 = -D / 2, z1 = D / 2;
  float y = snap(0.06);  // plinth top: the lowest board
  for (int i = 0; i < boards; ++i) {
    const float clearance = snap(uniformIn(rng, 0.24, 0.38));
    Bay b;
    b.y = y;
    b.clearance = clearance;
    b.x0 = x0 + side + s;
    b.x1 = x1 - side - s;
    b.z0 = z0 + back + s;
    b.z1 = z1 - s;
    b.contact = static_cast<int>(std::lround(y / s));
    bays.push_back(b);
    y += clearance + board;
  }
  const float H = y;  // the top board's top
  auto mesh = std::make_shared<Mesh>();
  mesh->materials.push_back({"wood", glm::vec3(0.62f, 0.46f, 0.3f), 1.f});
  appendBox(*mesh, {x0, 0, z0}, {x0 + side, H, z1});                        // left side
  appendBox(*mesh, {x1 - side, 0, z0}, {x1, H, z1});                        // right side
  appendBox(*mesh, {x0 + side, 0, z0}, {x1 - side, H, z0 + back});          // back
  appendBox(*mesh, {x0 + side, 0, z0 + back}, {x1 - side, bays[0].y, z1});  // plinth
  for (const auto& b : bays)
    appendBox(*mesh, {x0 + side, b.y + b.clearance, z0 + back}, {x1 - side, b.y + b.clearance + board, z1});
  return mesh;
}

// The open compartments of a catalog shelf placed in the room frame, found in its
// voxels: columns where solid voxels end and at least 0.12 m of free space follows
// below more solid (enclosed cavities are solid after hole filling, so closed
// cabinets have none). The board top itself comes from the mesh's upward faces.
std::vector<Bay> catalogBays(const Mesh& placed, const OccupancyGrid& occ, glm::ivec3 shift, float s) {
  std::map<int, std::vector<std::pair<glm::ivec2, int>>> supports;  // top layer -> (column, free run)
  for (int z = 0; z < occ.dims.z; ++z)
    for (int x = 0; x < occ.dims.x; ++x)
      for (int y = 0; y + 1 < occ.dims.y; ++y) {
        if (!occ.data[occ.offset(x, y, z)] || occ.data[occ.offset(x, y + 1, z)]) continue;
        int run = 0;
        while (y + 1 + run < occ.dims.y && !occ.data[occ.offset(x, y + 1 + run, z)]) ++run;
        if (y + 1 + run >= occ.dims.y) continue;  // open to the sky: the shelf's top
        if (run * s >= 0.12f) supports[y + 1].push_back({{x, z}, run});
      }
  std::vector<Bay> bays;
  for (const auto& [top, cols] : supports) {
    // Columns per x, and the common z range and clearance.
    std::map<int, std::pair<int, int>> zr;  // x -> (min z, max z)
    std::map<int, int> run_of;
    for (const auto& [c, run] : cols) {
      auto it = zr.find(c.x);
      if (it == zr.end()) zr[c.x] = {c.y, c.y};
      else it->second = {std::min(it->second.first, c.y), std::max(it->second.second, c.y)};
      run_of[c.x] = run_of.count(c.x) ? std::min(run_of[c.x], run) : run;
    }
    // Contiguous x intervals at least 0.12 m deep.
    int start = -1, prev = -10, zlo = 0, zhi = 1 << 30, run = 1 << 30;
    auto flush = [&](int end) {
      if (start < 0) return;
      const float w = (end - start + 1) * s, d = (zhi - zlo + 1) * s;
      if (w >= 0.15f && d >= 0.12f) {
        Bay b;
        const glm::ivec3 lo = occ.lo + shift;
        b.x0 = (lo.x + start + 1) * s;
        b.x1 = (lo.x + end) * s;
        b.z0 = (lo.z + zlo + 1) * s;
        b.z1 = (lo.z + zhi) * s;
        // The exact board top: the highest upward face near the voxel estimate.
        const float est = (lo.y + top) * s;
        float best = -1e9f;
        for (const auto& t : placed.triangles) {
          const glm::vec3 a = placed.vertices[t.x], bb = placed.vertices[t.y], c = placed.vertices[t.z];
          const glm::vec3 n = glm::cross(bb - a, c - a);
          const float len = glm::length(n);
          if (!(len > 1e-12f) || n.y / len < 0.999f) continue;
          const glm::vec3 m = (a + bb + c) / 3.f;
          if (a.y < est - 1.6f * s || a.y > est - 0.2f * s) continue;
          if (m.x < b.x0 - 0.1f || m.x > b.x1 + 0.1f || m.z < b.z0 - 0.1f || m.z > b.z1 + 0.1f) continue;
          best = std::max(best, a.y);
        }
        if (best > -1e8f) {
          b.y = best;
          b.clearance = run * s;
          b.contact = static_cast<int>(std::floor(best / s)) + 1;
          bays.push_back(b);
        }
      }
      start = -1;
      zlo = 0;
      zhi = 1 << 30;
      run = 1 << 30;
    };
    for (const auto& [x, r] : zr) {
      const int depth = r.second - r.first + 1;
      if (depth * s < 0.12f) continue;
      if (x != prev + 1) flush(prev);
      if (start < 0) {
        start = x;
        zlo = r.first;
        zhi = r.second;
      } else {
        zlo = std::max(zlo, r.first);
        zhi = std::min(zhi, r.second);
      }
      run = std::min(run, run_of[x]);
      prev = x;
    }
    flush(prev);
  }
  return bays;
}

}  // namespace

bool layoutShelf(const LayoutContext& ctx, Rng& rng, Plan& plan) {
  plan.objects.clear();
  plan.structure.clear();
  plan.generated.clear();
  const float s = ctx.voxel_size;
  // Half of the scenes take a catalog shelf where the CAD folder has open ones.
  const bool test = plan.split == "test";
  const ModelEntry* catalog = chance(rng, 0.5) ? ctx.pool.pick("largeshelf", rng, test) : nullptr;
  std::vector<Bay> bays;
  std::shared_ptr<const Mesh> placed;
  std::shared_ptr<const OccupancyGrid> shelf_occ;
  glm::ivec3 shift(0);
  Placement st;
  st.cls = "largeshelf";
  if (catalog) {
    // Centred on the room origin, bottom on the floor, snapped to the lattice.
    const glm::vec3 c = catalog->bounds.centre();
    const int i = static_cast<int>(std::lround(-c.x / s)), kz = static_cast<int>(std::lround(-c.z / s));
    int j;
    std::int64_t res;
    splitHeight(-catalog->bounds.lo.y, s, j, res);
    st.model = catalog;
    st.model_id = catalog->id;
    st.pos = glm::vec3(i * s, static_cast<float>(j * static_cast<double>(s) + res * 1e-5), kz * s);
    st.box = placementBox(catalog->bounds, 0, st.pos, "largeshelf");
    shift = glm::ivec3(i, j, kz);
    shelf_occ = ctx.cache.get(catalog->id, 0, res);
    auto m = std::make_shared<Mesh>(*ctx.db.loadMesh(catalog->id));
    m->transform(glm::translate(glm::mat4(1.f), st.pos));
    placed = m;
    bays = catalogBays(*placed, *shelf_occ, shift, s);
    if (bays.empty()) return false;  // a closed cabinet: try again
  } else {
    auto mesh = parametricShelf(rng, s, bays);
    st.model_id = plan.house_id + "-body";
    st.box = placementBox(mesh->bounds(), 0, glm::vec3(0.f), "largeshelf");
    plan.generated.emplace_back(st.model_id, mesh);
    Lattice lat;
    lat.voxel_size = s;
    shelf_occ = std::make_shared<const OccupancyGrid>(voxelizeMesh(*mesh, lat, VoxelizeOptions{}));
    placed = mesh;
  }
  plan.structure.push_back(st);

  // The scene around it: a floor a little larger than the shelf, the ceiling above it.
  const Aabb sb = placed->bounds();
  const float m = 0.1f;
  plan.floor = normalisePolygon({{sb.lo.x - m, sb.lo.z - m}, {sb.hi.x + m, sb.lo.z - m},
                                 {sb.hi.x + m, sb.hi.z + m}, {sb.lo.x - m, sb.hi.z + m}});
  // The floor's bounding box is the room frame's centre: keep it at the origin.
  const glm::vec2 centre(0.5f * (sb.lo.x + sb.hi.x), 0.5f * (sb.lo.z + sb.hi.z));
  if (glm::length(centre) > 1e-4f) {
    const float hw = std::max(std::abs(sb.lo.x), std::abs(sb.hi.x)) + m;
    const float hd = std::max(std::abs(sb.lo.z), std::abs(sb.hi.z)) + m;
    plan.floor = normalisePolygon({{-hw, -hd}, {hw, -hd}, {hw, hd}, {-hw, hd}});
  }
  plan.height = static_cast<float>((std::round((sb.hi.y + 0.1f) / s) + 0.5) * s);
  VoxelWorld world(s, plan.floor, static_cast<int>(std::floor(plan.height / s)));
  world.add(*shelf_occ, shift, -1);

  // Items on the boards, left to right, a theme a board.
  Placer p(ctx, plan, rng, world);
  const std::vector<std::vector<std::string>> themes = {
      {"bookcolumn", "bookcolumn", "bookstack"},
      {"bottle", "jar", "can", "cup", "wineglass", "foodbox", "foodbag"},
      {"bowl", "plate", "pot", "pan", "cup", "jar"},
      {"natureshelftrinkets", "jar", "bowl", "hardware", "bookstack"}};
  const int target = uniformIntMod(rng, 3, 20);
  std::vector<int> order(bays.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  libstdcxx::shuffle(order.begin(), order.end(), rng);
  for (int pass = 0; pass < 2 && p.count() < target; ++pass)
    for (int bi : order) {
      if (p.count() >= target) break;
      const Bay& bay = bays[static_cast<std::size_t>(bi)];
      const auto& theme = themes[static_cast<std::size_t>(uniformIntMod(rng, 0, static_cast<int>(themes.size()) - 1))];
      float cursor = bay.x0;
      int fails = 0;
      while (p.count() < target && fails < 6) {
        const std::string& cls = theme[static_cast<std::size_t>(uniformIntMod(rng, 0, static_cast<int>(theme.size()) - 1))];
        const bool book = cls == "bookcolumn" || cls == "bookstack";
        const int k = book ? 0 : uniformIntMod(rng, 0, 3);
        const ModelEntry* item = p.pick(cls, [&](const ModelEntry& e) {
          const glm::vec3 h = e.half();
          const float hx = k % 2 ? h.z : h.x, hz = k % 2 ? h.x : h.z;
          return 2 * h.y <= bay.clearance - 2 * s && 2 * hz <= bay.z1 - bay.z0 && 2 * hx <= (bay.x1 - bay.x0) / 2;
        });
        if (!item) {
          ++fails;
          continue;
        }
        const glm::vec3 h = item->half();
        const float hx = k % 2 ? h.z : h.x, hz = k % 2 ? h.x : h.z;
        const float x = cursor + static_cast<float>(uniformIn(rng, 0.0, book ? 0.01 : 0.06)) + hx;
        if (x + hx > bay.x1) break;  // the board is full
        const float z = book ? bay.z0 + hz
                             : static_cast<float>(uniformIn(rng, bay.z0 + hz, std::max(bay.z0 + hz, bay.z1 - hz)));
        const int idx = p.place(*item, k, {x, z}, bay.y - item->bounds.lo.y, bay.contact, bay.y);
        if (idx >= 0) {
          cursor = x + hx;
        } else {
          cursor += 2 * s;
          ++fails;
        }
      }
    }
  return p.count() >= 3;
}

}  // namespace voxscene::synth
