// The only translation unit that instantiates OpenVDB grids for the file format.
#include "voxscene/voxel/vdb_io.h"

#include <array>
#include <cstdint>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>
#include <openvdb/io/io.h>
#include <openvdb/openvdb.h>

#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/util/checksum.h"
#include "voxscene/util/limits.h"
#include "voxscene/util/text.h"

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

// The structure of an OpenVDB file walked with every length, offset and node count
// checked against the file's size before anything is read or allocated by it, so that a
// truncated or crafted file is refused in microseconds instead of OpenVDB allocating what
// its bytes claim (OpenVDB allocates a node for every bit of a child mask, and a buffer
// for the byte count a zip or blosc chunk claims, before it reads them). Taken: files of
// format 222 and later with grid offsets, grids of int32 or bool trees of the standard
// 5-4-3 shape, not instanced (what writeGrids writes). Then every node OpenVDB will make
// costs its bytes in the file, and every chunk it inflates lies in it, so its memory is a
// bounded multiple of the file's size. Returns each grid's grid_dims metadata where it has one.
class VdbStructure {
 public:
  explicit VdbStructure(const fs::path& path) : path_(path), f_(path, std::ios::binary) {
    std::error_code ec;
    size_ = end_ = fs::file_size(path, ec);
    if (!f_ || ec) throw IoError("cannot read " + path.string());
  }

  std::vector<glm::ivec3> walk() {
    const std::uint64_t magic = read<std::uint64_t>("the magic number");
    if ((magic & 0xffffffffu) != static_cast<std::uint32_t>(openvdb::OPENVDB_MAGIC)) fail("not an OpenVDB file");
    const auto version = read<std::uint32_t>("the file version");
    if (version < openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION || version > openvdb::OPENVDB_FILE_VERSION)
      fail("file format version " + std::to_string(version) + " is not one this reader takes (" +
           std::to_string(openvdb::OPENVDB_FILE_VERSION_NODE_MASK_COMPRESSION) + " to " +
           std::to_string(openvdb::OPENVDB_FILE_VERSION) + ")");
    const auto major = read<std::uint32_t>("the library version"), minor = read<std::uint32_t>("the library version");
    openvdb::io::setVersion(f_, openvdb::VersionId(major, minor), version);  // for Transform::read
    const char offsets = read<char>("the grid offsets flag");
    if (!offsets) fail("written as a stream, without grid offsets (write it with openvdb::io::File)");
    skip(36, "the UUID");
    skipMetaMap("the file's metadata");
    const auto grids = read<std::int32_t>("the grid count");
    if (grids < 0 || grids > 1024) fail("claims " + std::to_string(grids) + " grids");
    std::vector<glm::ivec3> dims;
    for (std::int32_t g = 0; g < grids; ++g) {
      const std::string name = readString("a grid name", 4096);
      const std::string g_name = "grid '" + name + "'";
      const std::string type = readString(g_name + " type", 4096);
      if (type != "Tree_int32_5_4_3" && type != "Tree_bool_5_4_3")
        fail(g_name + " is of type " + type.substr(0, 60) + ", not one voxscene reads (Tree_int32_5_4_3, Tree_bool_5_4_3)");
      value_bytes_ = type == "Tree_bool_5_4_3" ? 1 : 4;
      if (!readString(g_name + " instance parent", 4096).empty()) fail(g_name + " is an instance of another grid");
      const auto grid_pos = read<std::int64_t>(g_name + " offsets");
      const auto block_pos = read<std::int64_t>(g_name + " offsets");
      const auto end_pos = read<std::int64_t>(g_name + " offsets");
      const auto here = static_cast<std::int64_t>(f_.tellg());
      if (!(here <= grid_pos && grid_pos <= block_pos && block_pos <= end_pos))
        fail(g_name + " has offsets out of order (a corrupt file)");
      if (static_cast<std::uint64_t>(end_pos) > size_)
        fail("truncated: " + g_name + " ends at byte " + std::to_string(end_pos) + ", the file has " +
             std::to_string(size_));
      f_.seekg(grid_pos);
      end_ = static_cast<std::uint64_t>(block_pos);  // the topology lies before the buffers
      const auto compression = read<std::uint32_t>(g_name + " compression");
      chunked_ = compression & (openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_BLOSC);
      mask_compressed_ = compression & openvdb::io::COMPRESS_ACTIVE_MASK;
      dims.push_back(gridDims(g_name + " metadata"));
      skipTransform(g_name + " transform");
      leaves_ = 0;
      topology(g_name + " topology");
      if (static_cast<std::uint64_t>(f_.tellg()) != end_) fail(g_name + ": its topology does not end where its data begins");
      end_ = static_cast<std::uint64_t>(end_pos);
      buffers(g_name + " data");
      end_ = size_;
      f_.seekg(end_pos);
    }
    return dims;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw FormatError(path_.string() + ": " + what); }

  std::uint64_t left() { return end_ - static_cast<std::uint64_t>(f_.tellg()); }

  void need(std::uint64_t n, const std::string& what) {
    if (!f_ || static_cast<std::uint64_t>(f_.tellg()) > end_ || n > left()) fail("truncated or corrupt in " + what);
  }

  template <class T>
  T read(const std::string& what) {
    need(sizeof(T), what);
    T v{};
    f_.read(reinterpret_cast<char*>(&v), sizeof(T));
    return v;
  }

  void skip(std::uint64_t n, const std::string& what) {
    need(n, what);
    f_.seekg(static_cast<std::streamoff>(n), std::ios::cur);
  }

  std::uint32_t stringSize(const std::string& what, std::uint32_t max) {
    const auto n = read<std::uint32_t>(what);
    if (n > max) fail(what + " claims " + std::to_string(n) + " bytes");
    need(n, what);
    return n;
  }

  std::string readString(const std::string& what, std::uint32_t max) {
    std::string s(stringSize(what, max), '\0');
    f_.read(s.data(), static_cast<std::streamsize>(s.size()));
    return s;
  }

  void skipString(const std::string& what, std::uint32_t max) { skip(stringSize(what, max), what); }

  // One metadata value's byte count. OpenVDB ignores it for a type of fixed size (it
  // reads that size), so the two must agree or OpenVDB reads on out of step with this
  // walk; a delayed-load record allocates by the leaf count it holds first.
  std::uint32_t metaValueSize(const std::string& type, const std::string& what) {
    static const std::map<std::string, std::uint32_t> fixed = {
        {"bool", 1},   {"int32", 4},  {"int64", 8},  {"float", 4},  {"double", 8},  {"vec2i", 8},
        {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12}, {"vec3s", 12}, {"vec3d", 24}, {"vec4i", 16},
        {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64}, {"mat4d", 128}};
    const std::uint32_t n = stringSize(what, 1u << 30);
    if (auto it = fixed.find(type); it != fixed.end() && it->second != n)
      fail(what + ": a " + type + " value of " + std::to_string(n) + " bytes");
    if (type == "__delayedload" && n >= 4) {
      std::uint32_t leaves = 0;
      const auto at = f_.tellg();
      f_.read(reinterpret_cast<char*>(&leaves), 4);
      f_.seekg(at);
      checkMemoryBudget(9.0 * leaves, what + ": a delayed-load record of " + std::to_string(leaves) + " leaves");
    }
    return n;
  }

  void skipMetaMap(const std::string& what) {
    const auto count = read<std::uint32_t>(what);
    if (count > 4096) fail(what + " claims " + std::to_string(count) + " entries");
    for (std::uint32_t i = 0; i < count; ++i) {
      skipString(what, 4096);
      const std::string type = readString(what, 4096);
      skip(metaValueSize(type, what), what);
    }
  }

  // A grid's metadata (the MetaMap after its compression flags), skipped but for grid_dims.
  glm::ivec3 gridDims(const std::string& what) {
    glm::ivec3 dims(-1);
    const auto count = read<std::uint32_t>(what);
    if (count > 4096) fail(what + " claims " + std::to_string(count) + " entries");
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::string key = readString(what, 4096), type = readString(what, 4096);
      const std::uint32_t n = metaValueSize(type, what);
      if (key == "grid_dims" && type == "vec3i" && n == 12) {
        f_.read(reinterpret_cast<char*>(&dims[0]), 12);
      } else {
        skip(n, what);
      }
    }
    return dims;
  }

  // The transform: its map's type name checked here, the map itself (a few fixed-size
  // fields) read by OpenVDB.
  void skipTransform(const std::string& what) {
    const auto at = f_.tellg();
    const std::string map = readString(what, 256);
    if (!openvdb::math::MapRegistry::isRegistered(map)) fail(what + ": unknown map type");
    f_.seekg(at);
    try {
      openvdb::math::Transform().read(f_);
    } catch (const std::exception& e) {
      fail(what + ": " + shortLine(e.what()));
    }
    need(0, what);
  }

  // A node mask of `bits` bits: read, its set bits counted.
  std::size_t mask(std::size_t bits, const std::string& what) {
    need(bits / 8, what);
    f_.read(reinterpret_cast<char*>(mask_.data()), static_cast<std::streamsize>(bits / 8));
    std::size_t on = 0;
    for (std::size_t w = 0; w < bits / 64; ++w) on += static_cast<std::size_t>(__builtin_popcountll(mask_[w]));
    return on;
  }

  // What readCompressedValues reads of a node of `bits` values whose value mask has `on`
  // bits set: the count of values is fixed by the masks; a zip or blosc chunk claims its
  // byte count, which must lie in the file (OpenVDB allocates it before it reads).
  void compressedValues(std::size_t bits, std::size_t on, const std::string& what) {
    const auto metadata = read<std::int8_t>(what);
    if (metadata < 0 || metadata > 6) fail(what + ": unknown value metadata " + std::to_string(metadata));
    if (metadata == 2 || metadata == 4 || metadata == 5) skip(value_bytes_ * (metadata == 5 ? 2 : 1), what);
    if (metadata >= 3 && metadata <= 5) mask(bits, what);  // the selection mask
    const std::size_t bytes = (mask_compressed_ && metadata != 6 ? on : bits) * value_bytes_;
    if (!chunked_) return skip(bytes, what);
    const auto n = read<std::int64_t>(what);  // <= 0: -n bytes stored as they are
    // |n| in unsigned arithmetic (-INT64_MIN does not exist).
    const std::uint64_t claimed = n > 0 ? static_cast<std::uint64_t>(n) : std::uint64_t(0) - static_cast<std::uint64_t>(n);
    if (n <= 0 && claimed != bytes) fail(what + ": a stored chunk of the wrong size");
    if (claimed > left()) fail(what + ": a chunk claims " + std::to_string(claimed) + " bytes");
    skip(claimed, what);
  }

  // The leaves' data after the topology, in the same order: a value mask and the values
  // (int32), or the value and data masks (bool).
  void buffers(const std::string& what) {
    for (std::size_t l = 0; l < leaves_; ++l) {
      const std::size_t on = mask(512, what);
      if (value_bytes_ == 1) skip(512 / 8, what);
      else compressedValues(512, on, what);
    }
  }

  // Tree::readTopology and the nodes below: every child a mask bit makes must have its
  // bytes here before OpenVDB allocates it.
  void topology(const std::string& what) {
    read<std::int32_t>(what);  // buffer count
    skip(value_bytes_, what);  // background
    const auto tiles = read<std::uint32_t>(what), children = read<std::uint32_t>(what);
    if (tiles > left() / (12 + value_bytes_ + 1)) fail(what + " claims " + std::to_string(tiles) + " root tiles");
    skip(static_cast<std::uint64_t>(tiles) * (12 + value_bytes_ + 1), what);
    if (children > left() / (12 + 2 * 4096 + 1)) fail(what + " claims " + std::to_string(children) + " root children");
    for (std::uint32_t c = 0; c < children; ++c) {
      skip(12, what);  // origin
      internalNode(5, what);
    }
  }

  // InternalNode<..., log2dim>::readTopology: child mask, value mask, values, children.
  void internalNode(int log2dim, const std::string& what) {
    const std::size_t bits = std::size_t(1) << (3 * log2dim);
    const std::size_t children = mask(bits, what);
    const std::size_t values_on = mask(bits, what);
    compressedValues(bits, values_on, what);
    const std::size_t least = log2dim == 5 ? 2 * 512 + 1 : 512 / 8;  // the smallest child's bytes
    if (children > left() / least) fail(what + " claims " + std::to_string(children) + " children of a node");
    for (std::size_t c = 0; c < children; ++c) {
      if (log2dim == 5) {
        internalNode(4, what);
      } else {
        skip(512 / 8, what);  // a leaf's topology: its value mask
        ++leaves_;
      }
    }
  }

  fs::path path_;
  std::ifstream f_;
  std::uint64_t size_ = 0, end_ = 0;
  std::size_t value_bytes_ = 4, leaves_ = 0;
  bool mask_compressed_ = false, chunked_ = false;
  std::array<std::uint64_t, 32768 / 64> mask_{};
};

// Reads every grid once the file's structure checks out and the grids' dense boxes fit
// the memory budget; OpenVDB's own messages are cut to one short line.
openvdb::GridPtrVecPtr readGrids(const fs::path& path, double bytes_per_cell) {
  initVdb();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IoError("VDB file not found: " + path.string());
  const double file_bytes = static_cast<double>(fs::file_size(path, ec));
  checkInputSize(file_bytes, path.string());
  for (const glm::ivec3& d : VdbStructure(path).walk())
    if (d.x >= 0 && d.y >= 0 && d.z >= 0) checkGridBudget(d.x, d.y, d.z, bytes_per_cell, path.string());
  // Each node OpenVDB makes has its bytes in the file (VdbStructure): at most about 34
  // bytes of tree a byte of topology.
  checkMemoryBudget(34.0 * file_bytes, path.string() + ": the tree its topology may make");
  try {
    openvdb::io::File file(path.string());
    file.open();
    auto grids = file.getGrids();
    file.close();
    return grids;
  } catch (const std::exception& e) {  // openvdb::Exception, and what a corrupt stream makes the std library throw
    throw FormatError(path.string() + ": cannot read VDB: " + shortLine(e.what()));
  }
}

openvdb::GridBase::Ptr findGrid(const openvdb::GridPtrVec& grids, const std::string& name, const fs::path& path) {
  for (const auto& g : grids)
    if (g->getName() == name) return g;
  throw FormatError(path.string() + ": no grid named '" + name + "'");
}

// What openvdb::io::File::write writes, into memory (OpenVDB's file writer does not
// report a failed write), then to disk by writeFileAtomic. The header's random UUID is
// replaced by one made from the SHA-256 of the rest, so that the same grids give the
// same file (a resumed run's outputs are byte-identical to an uninterrupted one's).
class MemoryArchive : public openvdb::io::Archive {
 public:
  std::string bytes(const openvdb::GridPtrVec& grids) const {
    std::ostringstream os(std::ios::binary);
    write(os, grids, /*seekable=*/true);
    std::string b = os.str();
    // magic (8), file version (4), library version (8), grid offsets flag (1), UUID (36)
    constexpr std::size_t kUuidAt = 21, kUuidBytes = 36;
    VOX_CHECK(b.size() > kUuidAt + kUuidBytes && b[kUuidAt + 8] == '-' && b[kUuidAt + 13] == '-');
    const std::string hex = sha256Hex(b.substr(kUuidAt + kUuidBytes));
    const std::string uuid = hex.substr(0, 8) + "-" + hex.substr(8, 4) + "-" + hex.substr(12, 4) + "-" +
                             hex.substr(16, 4) + "-" + hex.substr(20, 12);
    b.replace(kUuidAt, kUuidBytes, uuid);
    return b;
  }
};

void writeGrids(const fs::path& path, const openvdb::GridPtrVec& grids) {
  std::string bytes;
  try {
    bytes = MemoryArchive().bytes(grids);
  } catch (const openvdb::Exception& e) {
    throw IoError(path.string() + ": cannot write VDB: " + shortLine(e.what()));
  }
  writeFileAtomic(path, bytes);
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
  auto grids = readGrids(path, 6.0);  // an InstanceGrid cell: int32 id + int16 class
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
  auto grids = readGrids(path, 1.0);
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
