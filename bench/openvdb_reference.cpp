#include "openvdb_reference.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/MeshToVolume.h>

#include "voxscene/error.h"

namespace voxscene::bench {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Voxel ijk of OpenVDB's index space has its centre at origin + (ijk + 0.5)·s: ours.
openvdb::math::Transform::Ptr latticeTransform(const Lattice& lattice) {
  const float s = lattice.voxel_size;
  auto xf = openvdb::math::Transform::createLinearTransform(s);
  const glm::vec3 t = lattice.origin + 0.5f * s;
  xf->postTranslate(openvdb::Vec3d(t.x, t.y, t.z));
  return xf;
}

// A dense box in lattice indices: [lo, lo + dims).
struct Box {
  glm::ivec3 lo{0}, dims{0};
  std::size_t size() const { return std::size_t(dims.x) * dims.y * dims.z; }
  openvdb::CoordBBox bbox() const {
    const glm::ivec3 hi = lo + dims - 1;
    return {openvdb::Coord(lo.x, lo.y, lo.z), openvdb::Coord(hi.x, hi.y, hi.z)};
  }
};

// The mesh bounds plus `pad` voxels: every voxel whose centre lies within `pad - 1`
// voxels of a triangle is inside it, and its border is beyond the band.
Box paddedBox(const Mesh& mesh, const Lattice& lattice, int pad) {
  const Aabb b = mesh.bounds();
  const glm::ivec3 lo = lattice.indexOf(b.lo) - pad;
  const glm::ivec3 hi = lattice.indexOf(b.hi) + pad;
  return {lo, hi - lo + 1};
}

// Copies any OpenVDB float grid into a dense buffer over `box` (x fastest, like ours).
std::vector<float> toDense(const openvdb::FloatGrid& grid, const Box& box) {
  std::vector<float> buf(box.size());
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(box.bbox(), buf.data());
  openvdb::tools::copyToDense(grid, dense);
  return buf;
}

// 6-connected flood from every non-band voxel on the border of the box; `state` holds
// 1 for band, 0 for unknown; reached voxels become 2.
void floodExterior(std::vector<std::uint8_t>& state, const glm::ivec3& d) {
  const std::size_t sx = 1, sy = std::size_t(d.x), sz = std::size_t(d.x) * d.y;
  std::vector<std::size_t> stack;
  auto seed = [&](int x, int y, int z) {
    const std::size_t i = z * sz + y * sy + x * sx;
    if (state[i] == 0) {
      state[i] = 2;
      stack.push_back(i);
    }
  };
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x)
        if (x == 0 || y == 0 || z == 0 || x == d.x - 1 || y == d.y - 1 || z == d.z - 1) seed(x, y, z);
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    const int x = int(i % sy), y = int((i / sy) % d.y), z = int(i / sz);
    auto visit = [&](std::size_t j) {
      if (state[j] == 0) {
        state[j] = 2;
        stack.push_back(j);
      }
    };
    if (x > 0) visit(i - sx);
    if (x + 1 < d.x) visit(i + sx);
    if (y > 0) visit(i - sy);
    if (y + 1 < d.y) visit(i + sy);
    if (z > 0) visit(i - sz);
    if (z + 1 < d.z) visit(i + sz);
  }
}

}  // namespace

const char* toString(ReferenceMethod m) {
  switch (m) {
    case ReferenceMethod::UdfFlood: return "openvdb_udf_flood";
    case ReferenceMethod::LevelSetInterior: return "openvdb_levelset_interior";
  }
  return "?";
}

void initOpenVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

void defaultBox(const Mesh& mesh, const Lattice& lattice, glm::ivec3* lo, glm::ivec3* dims) {
  const Box b = mesh.empty() ? Box{} : paddedBox(mesh, lattice, 1);
  *lo = b.lo;
  *dims = b.dims;
}

OccupancyGrid referenceOccupancy(ReferenceMethod m, const Mesh& mesh, const Lattice& lattice, float band,
                                 const glm::ivec3& lo, const glm::ivec3& dims, ReferenceStats* stats) {
  VOX_CHECK(lattice.voxel_size > 0.f);
  VOX_CHECK(band >= 0.f);
  initOpenVdb();
  ReferenceStats st;
  OccupancyGrid out(lo, dims, 0);
  if (mesh.empty()) {
    if (stats) *stats = st;
    return out;
  }

  auto t0 = Clock::now();
  std::vector<openvdb::Vec3s> points(mesh.vertices.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i] = openvdb::Vec3s(mesh.vertices[i].x, mesh.vertices[i].y, mesh.vertices[i].z);
  std::vector<openvdb::Vec3I> tris(mesh.triangles.size());
  for (std::size_t i = 0; i < tris.size(); ++i)
    tris[i] = openvdb::Vec3I(mesh.triangles[i].x, mesh.triangles[i].y, mesh.triangles[i].z);
  const auto xf = latticeTransform(lattice);
  // The narrow band must hold every voxel within b; one voxel more keeps its edge exact.
  const int pad = int(std::ceil(band)) + 1;
  const float half_width = float(pad);
  const float band_world = band * lattice.voxel_size;
  const Box work = paddedBox(mesh, lattice, pad + 1);

  // state: 0 empty (or not yet known), 1 band, 2 exterior (flood), 3 interior.
  std::vector<std::uint8_t> state(work.size(), 0);
  if (m == ReferenceMethod::UdfFlood) {
    const std::vector<openvdb::Vec4I> no_quads;
    auto udf = openvdb::tools::meshToUnsignedDistanceField<openvdb::FloatGrid>(*xf, points, tris, no_quads,
                                                                               half_width);
    st.ms_openvdb = msSince(t0);
    auto t1 = Clock::now();
    const std::vector<float> d = toDense(*udf, work);
    for (std::size_t i = 0; i < d.size(); ++i) state[i] = d[i] <= band_world ? 1 : 0;
    floodExterior(state, work.dims);
    // Not reached from outside and not band: enclosed.
    for (auto& v : state) v = v == 2 ? 0 : v == 0 ? 3 : v;
    st.ms_dense = msSince(t1);
  } else {
    auto sdf = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xf, points, tris, half_width);
    auto interior = openvdb::tools::sdfInteriorMask(*sdf, 0.f);
    st.ms_openvdb = msSince(t0);
    auto t1 = Clock::now();
    const std::vector<float> d = toDense(*sdf, work);
    for (std::size_t i = 0; i < d.size(); ++i) state[i] = std::abs(d[i]) <= band_world ? 1 : 0;
    // Active voxels and tiles of the mask are the interior; clip each to the work box.
    const openvdb::CoordBBox wb = work.bbox();
    for (auto it = interior->cbeginValueOn(); it; ++it) {
      openvdb::CoordBBox b = it.getBoundingBox();
      b.intersect(wb);
      if (b.empty()) continue;
      for (int z = b.min().z(); z <= b.max().z(); ++z)
        for (int y = b.min().y(); y <= b.max().y(); ++y)
          for (int x = b.min().x(); x <= b.max().x(); ++x) {
            const std::size_t i = (std::size_t(z - work.lo.z) * work.dims.y + (y - work.lo.y)) * work.dims.x +
                                  (x - work.lo.x);
            if (state[i] == 0) state[i] = 3;
          }
    }
    st.ms_dense = msSince(t1);
  }

  // Crop the work box to the requested one; count over the requested box.
  const glm::ivec3 a = glm::max(lo, work.lo), b = glm::min(lo + dims, work.lo + work.dims);
  for (int z = a.z; z < b.z; ++z)
    for (int y = a.y; y < b.y; ++y)
      for (int x = a.x; x < b.x; ++x) {
        const std::size_t i =
            (std::size_t(z - work.lo.z) * work.dims.y + (y - work.lo.y)) * work.dims.x + (x - work.lo.x);
        const std::uint8_t v = state[i];
        if (v == 0) continue;
        out.at({x, y, z}) = 1;
        ++st.solid_voxels;
        st.band_voxels += v == 1;
      }
  st.interior_voxels = st.solid_voxels - st.band_voxels;
  if (stats) *stats = st;
  return out;
}

Overlap overlap(const OccupancyGrid& a, const OccupancyGrid& b) {
  Overlap o;
  if (a.size() == 0 && b.size() == 0) return o;
  glm::ivec3 lo, hi;
  if (a.size() == 0) {
    lo = b.lo, hi = b.lo + b.dims;
  } else if (b.size() == 0) {
    lo = a.lo, hi = a.lo + a.dims;
  } else {
    lo = glm::min(a.lo, b.lo), hi = glm::max(a.lo + a.dims, b.lo + b.dims);
  }
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) {
        const glm::ivec3 p(x, y, z);
        const bool va = a.get(p, 0) != 0, vb = b.get(p, 0) != 0;
        o.a += va;
        o.b += vb;
        o.both += va && vb;
        o.either += va || vb;
      }
  return o;
}

std::size_t countSolid(const OccupancyGrid& g) {
  return std::size_t(std::count_if(g.data.begin(), g.data.end(), [](std::uint8_t v) { return v != 0; }));
}

}  // namespace voxscene::bench
