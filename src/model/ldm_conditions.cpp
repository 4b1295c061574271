#include "voxscene/model/ldm_conditions.h"

#include <algorithm>
#include <cmath>

#include "voxscene/error.h"

namespace voxscene {

glm::vec3 BlockLattice::voxelCoords(const glm::vec3& world) const {
  const glm::vec3 local = frame.toLocal(world) / voxel_size;
  return local + glm::vec3(static_cast<float>(size) / 2.f - 0.5f) - glm::vec3(shift);
}

glm::vec3 BlockLattice::voxelCentre(int a, int b, int c) const {
  const glm::vec3 v = (glm::vec3(a, b, c) - glm::vec3(static_cast<float>(size) / 2.f - 0.5f) + glm::vec3(shift)) *
                      voxel_size;
  return frame.toWorld(v);
}

std::size_t BlockConditions::genCount(int cls) const {
  return static_cast<std::size_t>(std::count(gen.begin(), gen.end(), static_cast<std::int16_t>(cls)));
}
std::size_t BlockConditions::pendingCount(int cls) const {
  const std::uint64_t bit = std::uint64_t{1} << cls;
  return static_cast<std::size_t>(std::count_if(pending.begin(), pending.end(), [&](auto m) { return (m & bit) != 0; }));
}
std::size_t BlockConditions::targetBoxCount() const {
  return static_cast<std::size_t>(std::count_if(target.begin(), target.end(), [](auto t) { return (t & 1) != 0; }));
}
std::size_t BlockConditions::kernelCount() const {
  return static_cast<std::size_t>(std::count_if(target.begin(), target.end(), [](auto t) { return (t & 2) != 0; }));
}

namespace {

// Calls f(offset) for every block voxel whose centre lies inside `box` grown by
// `grow` metres per half extent. Visits only the voxels of the box's bounding range.
template <class F>
void forEachVoxelIn(const BlockLattice& L, const Box& box, const glm::vec3& grow, F&& f) {
  Box b = box;
  b.size += grow;
  if (b.size.x <= 0.f || b.size.y <= 0.f || b.size.z <= 0.f) return;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& c : b.corners()) {
    const glm::vec3 v = L.voxelCoords(c);
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  const int K = L.size;
  const glm::ivec3 a0 = glm::clamp(glm::ivec3(glm::floor(lo)), glm::ivec3(0), glm::ivec3(K - 1));
  const glm::ivec3 a1 = glm::clamp(glm::ivec3(glm::ceil(hi)), glm::ivec3(0), glm::ivec3(K - 1));
  if (hi.x < 0 || hi.y < 0 || hi.z < 0 || lo.x > K - 1 || lo.y > K - 1 || lo.z > K - 1) return;
  for (int c = a0.z; c <= a1.z; ++c)
    for (int bb = a0.y; bb <= a1.y; ++bb)
      for (int a = a0.x; a <= a1.x; ++a) {
        const glm::vec3 p = b.toLocal(L.voxelCentre(a, bb, c));
        if (std::abs(p.x) <= b.size.x && std::abs(p.y) <= b.size.y && std::abs(p.z) <= b.size.z)
          f((static_cast<std::size_t>(c) * K + bb) * K + a);
      }
}

}  // namespace

BlockConditions rasteriseConditions(const ConditionInputs& in) {
  const int K = in.lattice.size;
  const std::size_t n = static_cast<std::size_t>(K) * K * K;
  if (in.num_classes < 1 || in.num_classes > 64)
    throw FormatError("conditions: " + std::to_string(in.num_classes) + " object classes (supported: 1 to 64)");
  if (!in.cls || !in.instance || in.cls->size() != n || in.instance->size() != n)
    throw FormatError("conditions: class and instance arrays must hold K^3 = " + std::to_string(n) + " voxels");
  if (!(in.lattice.voxel_size > 0.f)) throw FormatError("conditions: voxel size must be positive");
  BlockConditions out;
  out.size = K;
  out.num_classes = in.num_classes;
  out.gen.assign(n, -1);
  out.pending.assign(n, 0);
  out.target.assign(n, 0);
  out.target_class = in.target.cls >= 0 && in.target.cls < in.num_classes ? in.target.cls : -1;

  const auto& cls = *in.cls;
  const auto& inst = *in.instance;
  const std::int16_t structure = static_cast<std::int16_t>(in.num_classes);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t id = inst[i];
    if (id == 0) continue;
    if (id < 0 || (in.generated && in.generated(id)))
      out.gen[i] = (id < 0 || cls[i] < 0 || cls[i] >= in.num_classes) ? structure : cls[i];
  }
  const glm::vec3 grow = glm::vec3(in.expand) * in.lattice.voxel_size;
  for (const ClassBox& p : in.pending) {
    if (p.cls < 0 || p.cls >= in.num_classes) continue;  // no class channel to draw into
    const std::uint64_t bit = std::uint64_t{1} << p.cls;
    forEachVoxelIn(in.lattice, p.box, grow, [&](std::size_t i) { out.pending[i] |= bit; });
  }
  forEachVoxelIn(in.lattice, in.target.box, grow, [&](std::size_t i) { out.target[i] |= 1; });
  // Kernel: a (2E+1)-voxel box around the anchor centre, along the block axes.
  const glm::vec3 c = in.lattice.voxelCoords(in.target.box.position);
  const glm::vec3 r = glm::vec3(in.expand) + 0.5f;
  const glm::ivec3 k0 = glm::max(glm::ivec3(glm::ceil(c - r)), glm::ivec3(0));
  const glm::ivec3 k1 = glm::min(glm::ivec3(glm::floor(c + r)), glm::ivec3(K - 1));
  for (int z = k0.z; z <= k1.z; ++z)
    for (int y = k0.y; y <= k1.y; ++y)
      for (int x = k0.x; x <= k1.x; ++x) out.target[(static_cast<std::size_t>(z) * K + y) * K + x] |= 2;
  return out;
}

}  // namespace voxscene
