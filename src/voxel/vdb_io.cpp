// The only translation unit that instantiates OpenVDB grids for the file format.
#include "voxscene/voxel/vdb_io.h"

#include <mutex>

#include <nlohmann/json.hpp>
#include <openvdb/openvdb.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"

namespace voxscene {
namespace fs = std::filesystem;
namespace {

void initVdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr latticeTransform(const Lattice& lat) {
  auto xf = openvdb::math::Transform::createLinearTransform(lat.voxel_size);
  const glm::vec3 t = lat.origin + 0.5f * lat.voxel_size;
  xf->postTranslate(openvdb::Vec3d(t.x, t.y, t.z));
  return xf;
}

void setLatticeMeta(openvdb::GridBase& g, const Lattice& lat, glm::ivec3 lo, glm::ivec3 dims) {
  g.insertMeta("voxel_size", openvdb::FloatMetadata(lat.voxel_size));
  g.insertMeta("origin", openvdb::Vec3SMetadata(openvdb::Vec3s(lat.origin.x, lat.origin.y, lat.origin.z)));
  g.insertMeta("grid_lo", openvdb::Vec3IMetadata(openvdb::Vec3i(lo.x, lo.y, lo.z)));
  g.insertMeta("grid_dims", openvdb::Vec3IMetadata(openvdb::Vec3i(dims.x, dims.y, dims.z)));
}

template <class M, class T>
T requireMeta(const openvdb::GridBase& g, const std::string& key, const fs::path& path) {
  auto m = g.getMetadata<M>(key);
  if (!m) throw FormatError(path.string() + ": grid '" + g.getName() + "' lacks metadata '" + key + "'");
  return m->value();
}

void readLatticeMeta(const openvdb::GridBase& g, const fs::path& path, Lattice& lat, glm::ivec3& lo,
                     glm::ivec3& dims) {
  lat.voxel_size = requireMeta<openvdb::FloatMetadata, float>(g, "voxel_size", path);
  const auto o = requireMeta<openvdb::Vec3SMetadata, openvdb::Vec3s>(g, "origin", path);
  const auto l = requireMeta<openvdb::Vec3IMetadata, openvdb::Vec3i>(g, "grid_lo", path);
  const auto d = requireMeta<openvdb::Vec3IMetadata, openvdb::Vec3i>(g, "grid_dims", path);
  lat.origin = {o.x(), o.y(), o.z()};
  lo = {l.x(), l.y(), l.z()};
  dims = {d.x(), d.y(), d.z()};
  if (dims.x < 0 || dims.y < 0 || dims.z < 0 || !(lat.voxel_size > 0.f))
    throw FormatError(path.string() + ": invalid grid_dims or voxel_size metadata");
}

openvdb::GridPtrVecPtr readGrids(const fs::path& path) {
  initVdb();
  if (!fs::is_regular_file(path)) throw IoError("VDB file not found: " + path.string());
  try {
    openvdb::io::File file(path.string());
    file.open();
    auto grids = file.getGrids();
    file.close();
    return grids;
  } catch (const openvdb::Exception& e) {
    throw FormatError(path.string() + ": cannot read VDB: " + e.what());
  }
}

openvdb::GridBase::Ptr findGrid(const openvdb::GridPtrVec& grids, const std::string& name, const fs::path& path) {
  for (const auto& g : grids)
    if (g->getName() == name) return g;
  throw FormatError(path.string() + ": no grid named '" + name + "'");
}

void writeGrids(const fs::path& path, const openvdb::GridPtrVec& grids) {
  writeAtomically(path, [&](const fs::path& tmp) {
    try {
      openvdb::io::File file(tmp.string());
      file.write(grids);
      file.close();
    } catch (const openvdb::Exception& e) {
      throw IoError(tmp.string() + ": cannot write VDB: " + e.what());
    }
  });
}

}  // namespace

void writeInstanceGridVdb(const fs::path& path, const InstanceGrid& grid,
                          const std::map<std::string, std::string>& extra) {
  initVdb();
  auto inst = openvdb::Int32Grid::create(InstanceGrid::kFree);
  auto sem = openvdb::Int32Grid::create(static_cast<int>(InstanceGrid::kNoClass));
  inst->setName("instance");
  sem->setName("semantic");
  inst->setGridClass(openvdb::GRID_UNKNOWN);
  auto ia = inst->getAccessor();
  auto sa = sem->getAccessor();
  const glm::ivec3 lo = grid.lo(), d = grid.dims();
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x) {
        const glm::ivec3 p = lo + glm::ivec3(x, y, z);
        const std::int32_t id = grid.id(p);
        if (id == InstanceGrid::kFree) continue;
        const openvdb::Coord c(p.x, p.y, p.z);
        ia.setValue(c, id);
        sa.setValue(c, grid.cls(p));
      }
  const std::string names = nlohmann::json(grid.class_names).dump();
  for (auto g : {openvdb::GridBase::Ptr(inst), openvdb::GridBase::Ptr(sem)}) {
    g->setTransform(latticeTransform(grid.lattice()));
    setLatticeMeta(*g, grid.lattice(), lo, d);
    g->insertMeta("class_names", openvdb::StringMetadata(names));
    g->insertMeta("format", openvdb::StringMetadata("voxscene-grid"));
    for (const auto& [k, v] : extra) g->insertMeta(k, openvdb::StringMetadata(v));
  }
  writeGrids(path, {inst, sem});
}

InstanceGrid readInstanceGridVdb(const fs::path& path, std::map<std::string, std::string>* extra) {
  auto grids = readGrids(path);
  auto inst = openvdb::gridPtrCast<openvdb::Int32Grid>(findGrid(*grids, "instance", path));
  auto sem = openvdb::gridPtrCast<openvdb::Int32Grid>(findGrid(*grids, "semantic", path));
  if (!inst || !sem) throw FormatError(path.string() + ": 'instance'/'semantic' grids must be Int32");
  Lattice lat;
  glm::ivec3 lo, dims;
  readLatticeMeta(*inst, path, lat, lo, dims);
  InstanceGrid grid(lat, lo, dims);
  try {
    grid.class_names = nlohmann::json::parse(requireMeta<openvdb::StringMetadata, std::string>(*inst, "class_names", path))
                           .get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path.string() + ": metadata 'class_names' is not a JSON list of strings");
  }
  auto sa = sem->getConstAccessor();
  for (auto it = inst->cbeginValueOn(); it; ++it) {
    const openvdb::Coord c = it.getCoord();
    const glm::ivec3 p(c.x(), c.y(), c.z());
    if (!grid.contains(p)) throw FormatError(path.string() + ": active voxel outside grid_lo/grid_dims");
    grid.set(p, *it, static_cast<std::int16_t>(sa.getValue(c)));
  }
  if (extra) {
    for (auto m = inst->beginMeta(); m != inst->endMeta(); ++m)
      if (m->second->typeName() == openvdb::StringMetadata::staticTypeName() && m->first != "class_names")
        (*extra)[m->first] = m->second->str();
  }
  return grid;
}

void writeOccupancyVdb(const fs::path& path, const OccupancyGrid& occ, const Lattice& lattice) {
  initVdb();
  auto g = openvdb::BoolGrid::create(false);
  g->setName("occupancy");
  auto a = g->getAccessor();
  for (int z = 0; z < occ.dims.z; ++z)
    for (int y = 0; y < occ.dims.y; ++y)
      for (int x = 0; x < occ.dims.x; ++x)
        if (occ.data[occ.offset(x, y, z)]) a.setValue(openvdb::Coord(occ.lo.x + x, occ.lo.y + y, occ.lo.z + z), true);
  g->setTransform(latticeTransform(lattice));
  setLatticeMeta(*g, lattice, occ.lo, occ.dims);
  g->insertMeta("format", openvdb::StringMetadata("voxscene-occupancy"));
  writeGrids(path, {g});
}

OccupancyGrid readOccupancyVdb(const fs::path& path, Lattice* lattice) {
  auto grids = readGrids(path);
  auto g = openvdb::gridPtrCast<openvdb::BoolGrid>(findGrid(*grids, "occupancy", path));
  if (!g) throw FormatError(path.string() + ": grid 'occupancy' must be Bool");
  Lattice lat;
  glm::ivec3 lo, dims;
  readLatticeMeta(*g, path, lat, lo, dims);
  OccupancyGrid occ(lo, dims, 0);
  for (auto it = g->cbeginValueOn(); it; ++it) {
    const openvdb::Coord c = it.getCoord();
    const glm::ivec3 p(c.x(), c.y(), c.z());
    if (occ.contains(p)) occ.at(p) = 1;
  }
  if (lattice) *lattice = lat;
  return occ;
}

}  // namespace voxscene
