#include "voxscene/voxel/voxelizer.h"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "util/embree_device.h"
#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/util/limits.h"

namespace voxscene {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5);
// returns the squared distance.
float pointTriangleDistance2(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  auto d2of = [&](const glm::vec3& q) {
    const glm::vec3 d = p - q;
    return glm::dot(d, d);
  };
  if (d1 <= 0.f && d2 <= 0.f) return d2of(a);
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.f && d4 <= d3) return d2of(b);
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.f && d1 >= 0.f && d3 <= 0.f) return d2of(a + ab * (d1 / (d1 - d3)));
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.f && d5 <= d6) return d2of(c);
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.f && d2 >= 0.f && d6 <= 0.f) return d2of(a + ac * (d2 / (d2 - d6)));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.f && (d4 - d3) >= 0.f && (d5 - d6) >= 0.f)
    return d2of(b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const float denom = 1.f / (va + vb + vc);
  return d2of(a + ab * (vb * denom) + ac * (vc * denom));
}

// Marks every voxel whose centre lies within `band` of a triangle. Vertices are in
// local voxel units: voxel (x,y,z) has its centre at (x,y,z).
void markSurfaceBand(const std::vector<glm::vec3>& v, const std::vector<glm::ivec3>& tris, float band,
                     OccupancyGrid& surf) {
  const glm::ivec3 dmax = surf.dims - 1;
  const float band2 = band * band;
  for (const auto& t : tris) {
    const glm::vec3 a = v[t.x], b = v[t.y], c = v[t.z];
    const glm::ivec3 lo = glm::max(glm::ivec3(glm::ceil(glm::min(a, glm::min(b, c)) - band)), glm::ivec3(0));
    const glm::ivec3 hi = glm::min(glm::ivec3(glm::floor(glm::max(a, glm::max(b, c)) + band)), dmax);
    glm::vec3 n = glm::cross(b - a, c - a);
    const float nlen = glm::length(n);
    if (!(nlen > 0.f)) continue;
    n /= nlen;
    const float plane = glm::dot(n, a);
    for (int z = lo.z; z <= hi.z; ++z)
      for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) {
          const glm::vec3 p(x, y, z);
          // Cheap reject by the plane distance before the exact test.
          const float dp = glm::dot(n, p) - plane;
          if (dp * dp > band2) continue;
          std::uint8_t& cell = surf.data[surf.offset(x, y, z)];
          if (cell) continue;
          if (pointTriangleDistance2(p, a, b, c) <= band2) cell = 1;
        }
  }
}

// Exterior flood fill: 6-connected from the border through non-surface voxels.
// Returns the mask of exterior voxels.
OccupancyGrid floodExterior(const OccupancyGrid& surf) {
  OccupancyGrid ext(surf.lo, surf.dims, 0);
  const glm::ivec3 d = surf.dims;
  std::vector<glm::ivec3> stack;
  auto push = [&](int x, int y, int z) {
    const std::size_t o = surf.offset(x, y, z);
    if (surf.data[o] || ext.data[o]) return;
    ext.data[o] = 1;
    stack.emplace_back(x, y, z);
  };
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x)
        if (x == 0 || y == 0 || z == 0 || x == d.x - 1 || y == d.y - 1 || z == d.z - 1) push(x, y, z);
  while (!stack.empty()) {
    const glm::ivec3 p = stack.back();
    stack.pop_back();
    if (p.x > 0) push(p.x - 1, p.y, p.z);
    if (p.x < d.x - 1) push(p.x + 1, p.y, p.z);
    if (p.y > 0) push(p.x, p.y - 1, p.z);
    if (p.y < d.y - 1) push(p.x, p.y + 1, p.z);
    if (p.z > 0) push(p.x, p.y, p.z - 1);
    if (p.z < d.z - 1) push(p.x, p.y, p.z + 1);
  }
  return ext;
}

// Intersection context that records every hit distance and rejects it, so that one
// traversal reports all crossings of each ray. Rays carry their packet lane in `id`.
constexpr int kPacket = 16;
struct HitCollector {
  RTCIntersectContext ctx;
  std::vector<float>* hits;  // [kPacket] lists
};

void collectHits(const RTCFilterFunctionNArguments* args) {
  auto* col = reinterpret_cast<HitCollector*>(args->context);
  for (unsigned k = 0; k < args->N; ++k) {
    if (args->valid[k] != -1) continue;
    col->hits[RTCRayN_id(args->ray, args->N, k)].push_back(RTCRayN_tfar(args->ray, args->N, k));
    args->valid[k] = 0;
  }
}

// Strides of the three axes in a grid's linear layout.
glm::ivec3 strides(const glm::ivec3& d) { return {1, d.x, d.x * d.y}; }

// Voxels that parity could possibly add: not yet solid and "sandwiched" (occupied
// voxels both before and after on the column) along at least two axes. A ray's
// crossing at p lies within 0.5 voxel of a centre of its column, which is surface when
// b >= 0.5; so an inside vote needs a sandwich, and two votes need two. Prunes most
// rays (and often the whole BVH build) without changing the result.
std::vector<std::uint8_t> parityCandidates(const OccupancyGrid& solid) {
  const glm::ivec3 d = solid.dims, st = strides(d);
  std::vector<std::uint8_t> sandwiched(solid.size(), 0);
  std::vector<std::uint8_t> before;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    before.assign(static_cast<std::size_t>(d[axis]), 0);
    for (int j = 0; j < d[w]; ++j)
      for (int i = 0; i < d[u]; ++i) {
        const std::size_t base = static_cast<std::size_t>(i) * st[u] + static_cast<std::size_t>(j) * st[w];
        bool seen = false;
        for (int c = 0; c < d[axis]; ++c) {
          before[c] = seen;
          seen = seen || solid.data[base + static_cast<std::size_t>(c) * st[axis]];
        }
        seen = false;
        for (int c = d[axis] - 1; c >= 0; --c) {
          const std::size_t o = base + static_cast<std::size_t>(c) * st[axis];
          if (!solid.data[o] && seen && before[c]) sandwiched[o]++;
          seen = seen || solid.data[o];
        }
      }
  }
  for (auto& v : sandwiched) v = v >= 2;
  return sandwiched;
}

// Columns along `axis` that hold a candidate, as (i, j) in the (u, w) plane, u = axis+1
// and w = axis+2 (mod 3); `mask` gets the same as a [d[u] x d[w]] bitmap.
std::vector<glm::ivec2> candidateColumns(const glm::ivec3& d, int axis, const std::vector<std::uint8_t>& candidate,
                                         std::vector<std::uint8_t>& mask) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  const glm::ivec3 st = strides(d);
  std::vector<glm::ivec2> columns;
  mask.assign(static_cast<std::size_t>(d[u]) * d[w], 0);
  for (int j = 0; j < d[w]; ++j)
    for (int i = 0; i < d[u]; ++i) {
      const std::size_t base = static_cast<std::size_t>(i) * st[u] + static_cast<std::size_t>(j) * st[w];
      for (int c = 0; c < d[axis]; ++c)
        if (candidate[base + static_cast<std::size_t>(c) * st[axis]]) {
          columns.emplace_back(i, j);
          mask[static_cast<std::size_t>(j) * d[u] + i] = 1;
          break;
        }
    }
  return columns;
}

// Whether the triangle's projection along `axis` may cover a column of `mask` (its 2D
// bounding box holds one): the triangles that no ray can meet stay out of the BVH.
bool touchesColumns(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::ivec3& d, int axis,
                    const std::vector<std::uint8_t>& mask) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  const int i0 = std::max(0, static_cast<int>(std::ceil(std::min({a[u], b[u], c[u]}))));
  const int i1 = std::min(d[u] - 1, static_cast<int>(std::floor(std::max({a[u], b[u], c[u]}))));
  const int j0 = std::max(0, static_cast<int>(std::ceil(std::min({a[w], b[w], c[w]}))));
  const int j1 = std::min(d[w] - 1, static_cast<int>(std::floor(std::max({a[w], b[w], c[w]}))));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (mask[static_cast<std::size_t>(j) * d[u] + i]) return true;
  return false;
}

// Parity votes along one axis for the candidate voxels: one ray per column that holds
// a candidate, through the voxel centres; with an even number of crossings each
// candidate gets a valid vote, inside when an odd number of crossings precede it.
void parityVotes(RTCScene scene, const glm::ivec3& d, int axis, const std::vector<glm::ivec2>& columns,
                 const std::vector<std::uint8_t>& candidate, std::vector<std::uint8_t>& valid,
                 std::vector<std::uint8_t>& inside) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  const glm::ivec3 st = strides(d);
  std::vector<float> hits[kPacket];
  HitCollector col;
  rtcInitIntersectContext(&col.ctx);
  col.ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  col.ctx.filter = collectHits;
  col.hits = hits;
  // Neighbouring parallel rays in packets of 16: coherent traversal.
  for (std::size_t first = 0; first < columns.size(); first += kPacket) {
    const int n = static_cast<int>(std::min<std::size_t>(kPacket, columns.size() - first));
    // Embree requires both 64-byte aligned for 16-wide packets.
    alignas(64) RTCRayHit16 rh;
    alignas(64) int lane_valid[kPacket];
    for (int k = 0; k < kPacket; ++k) {
      lane_valid[k] = k < n ? -1 : 0;
      const glm::ivec2 cw = columns[first + static_cast<std::size_t>(std::min(k, n - 1))];
      float org[3];
      org[axis] = -1.f;  // one voxel before the grid
      org[u] = static_cast<float>(cw.x);
      org[w] = static_cast<float>(cw.y);
      rh.ray.org_x[k] = org[0];
      rh.ray.org_y[k] = org[1];
      rh.ray.org_z[k] = org[2];
      rh.ray.dir_x[k] = axis == 0 ? 1.f : 0.f;
      rh.ray.dir_y[k] = axis == 1 ? 1.f : 0.f;
      rh.ray.dir_z[k] = axis == 2 ? 1.f : 0.f;
      rh.ray.tnear[k] = 0.f;
      rh.ray.tfar[k] = static_cast<float>(d[axis] + 2);
      rh.ray.time[k] = 0.f;
      rh.ray.mask[k] = 0xffffffffu;
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      hits[k].clear();
    }
    rtcIntersect16(lane_valid, scene, &col.ctx, &rh);

    for (int k = 0; k < n; ++k) {
      std::vector<float>& h = hits[k];
      std::sort(h.begin(), h.end());
      // Merge crossings closer than 1e-4 voxels: shared edges and duplicated faces.
      std::size_t m = h.empty() ? 0 : 1;
      for (std::size_t q = 1; q < h.size(); ++q)
        if (h[q] - h[m - 1] > 1e-4f) h[m++] = h[q];
      if (m % 2) continue;  // an odd count means the ray went through an opening: abstain
      const glm::ivec2 cw = columns[first + static_cast<std::size_t>(k)];
      const std::size_t base = static_cast<std::size_t>(cw.x) * st[u] + static_cast<std::size_t>(cw.y) * st[w];
      std::size_t next = 0;
      for (int c = 0; c < d[axis]; ++c) {
        const float t = static_cast<float>(c) + 1.f;  // distance from the ray origin to centre c
        while (next < m && h[next] < t) ++next;
        const std::size_t o = base + static_cast<std::size_t>(c) * st[axis];
        if (!candidate[o]) continue;
        valid[o]++;
        if (next % 2) inside[o]++;
      }
    }
  }
}

// Adds the voxels that ray parity finds inside (see the header), returns how many.
std::size_t addParityInterior(const std::vector<glm::vec3>& local, const std::vector<glm::ivec3>& tris, float band,
                              OccupancyGrid& solid, double& ms_bvh) {
  std::vector<std::uint8_t> candidate;
  if (band >= 0.5f) {
    candidate = parityCandidates(solid);
    if (std::find(candidate.begin(), candidate.end(), 1) == candidate.end()) return 0;
  } else {
    candidate.resize(solid.size());
    for (std::size_t i = 0; i < solid.size(); ++i) candidate[i] = !solid.data[i];
  }

  const glm::ivec3 d = solid.dims;
  std::vector<glm::ivec2> columns[3];
  std::vector<std::uint8_t> masks[3];
  for (int axis = 0; axis < 3; ++axis) columns[axis] = candidateColumns(d, axis, candidate, masks[axis]);
  std::vector<glm::ivec3> kept;
  kept.reserve(tris.size());
  for (const auto& t : tris) {
    const glm::vec3 &a = local[t.x], &b = local[t.y], &c = local[t.z];
    if (touchesColumns(a, b, c, d, 0, masks[0]) || touchesColumns(a, b, c, d, 1, masks[1]) ||
        touchesColumns(a, b, c, d, 2, masks[2]))
      kept.push_back(t);
  }

  const auto t0 = Clock::now();
  RTCDevice device = embreeDevice();
  RTCScene scene = rtcNewScene(device);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), local.size()));
  for (std::size_t i = 0; i < local.size(); ++i) {
    vb[3 * i] = local[i].x;
    vb[3 * i + 1] = local[i].y;
    vb[3 * i + 2] = local[i].z;
  }
  auto* ib = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    ib[3 * i] = static_cast<unsigned>(kept[i].x);
    ib[3 * i + 1] = static_cast<unsigned>(kept[i].y);
    ib[3 * i + 2] = static_cast<unsigned>(kept[i].z);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  // A low-quality (Morton) BVH: building costs as much as the few thousand rays.
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_LOW);
  rtcCommitScene(scene);
  ms_bvh = msSince(t0);

  std::vector<std::uint8_t> valid(solid.size(), 0), inside(solid.size(), 0);
  for (int axis = 0; axis < 3; ++axis) parityVotes(scene, d, axis, columns[axis], candidate, valid, inside);
  rtcReleaseScene(scene);
  std::size_t added = 0;
  for (std::size_t i = 0; i < solid.size(); ++i)
    if (candidate[i] && valid[i] >= 2 && inside[i] == valid[i]) {
      solid.data[i] = 1;
      ++added;
    }
  return added;
}

}  // namespace

OccupancyGrid voxelizeMesh(const Mesh& mesh, const Lattice& lattice, const VoxelizeOptions& opt,
                           VoxelizeStats* stats) {
  VoxelizeStats st;
  st.triangles = mesh.triangles.size();
  if (mesh.empty()) {
    if (stats) *stats = st;
    return OccupancyGrid{};
  }
  const float s = lattice.voxel_size;
  VOX_CHECK(s > 0.f);
  const float band = std::max(opt.surface_band, 0.f);

  // Lattice coordinates u = (p - origin)/s - 0.5 put voxel centres on integers.
  const Aabb bounds = mesh.bounds();
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = mesh.vertices[t[k]];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw FormatError("voxelizeMesh: vertex " + std::to_string(t[k]) + " is not finite");
    }
  {
    // Before any integer conversion: an absurd extent must not overflow, nor allocate
    // (the surface, the solid and the exterior flood: three bytes a cell).
    const glm::dvec3 cells = (glm::dvec3(bounds.hi) - glm::dvec3(bounds.lo)) / static_cast<double>(s) + 2.0 * band + 3.0;
    char span[128];
    std::snprintf(span, sizeof span, "voxelizing a mesh of %.4g x %.4g x %.4g at voxel size %g",
                  bounds.hi.x - bounds.lo.x, bounds.hi.y - bounds.lo.y, bounds.hi.z - bounds.lo.z, s);
    checkGridBudget(cells.x, cells.y, cells.z, 3.0, span);
  }
  const glm::vec3 umin = (bounds.lo - lattice.origin) / s - 0.5f;
  const glm::vec3 umax = (bounds.hi - lattice.origin) / s - 0.5f;
  const glm::ivec3 lo = glm::ivec3(glm::ceil(umin - band)) - 1;
  const glm::ivec3 hi = glm::ivec3(glm::floor(umax + band)) + 1;
  OccupancyGrid surf(lo, hi - lo + 1, 0);

  // Vertices in local voxel units (voxel l's centre at l).
  std::vector<glm::vec3> local(mesh.vertices.size());
  const glm::vec3 shift = lattice.origin / s + 0.5f + glm::vec3(lo);
  for (std::size_t i = 0; i < local.size(); ++i) local[i] = mesh.vertices[i] / s - shift;

  auto t0 = Clock::now();
  markSurfaceBand(local, mesh.triangles, band, surf);
  st.ms_band = msSince(t0);

  OccupancyGrid solid = surf;
  for (auto c : surf.data) st.surface_voxels += c;

  if (opt.hole_fill) {
    t0 = Clock::now();
    const OccupancyGrid ext = floodExterior(surf);
    for (std::size_t i = 0; i < solid.data.size(); ++i)
      if (!ext.data[i] && !solid.data[i]) {
        solid.data[i] = 1;
        ++st.enclosed_voxels;
      }
    st.ms_fill = msSince(t0);
  }

  if (opt.parity) {
    t0 = Clock::now();
    st.parity_voxels = addParityInterior(local, mesh.triangles, band, solid, st.ms_bvh);
    st.ms_parity = msSince(t0);
  }
  st.solid_voxels = st.surface_voxels + st.enclosed_voxels + st.parity_voxels;
  if (stats) *stats = st;
  return solid;
}

Json toJson(const VoxelizeStats& s) {
  return Json{{"triangles", s.triangles},
              {"surface_voxels", s.surface_voxels},
              {"enclosed_voxels", s.enclosed_voxels},
              {"parity_voxels", s.parity_voxels},
              {"solid_voxels", s.solid_voxels},
              {"ms_band", s.ms_band},
              {"ms_fill", s.ms_fill},
              {"ms_parity", s.ms_parity},
              {"ms", s.ms_band + s.ms_fill + s.ms_parity}};
}

}  // namespace voxscene
