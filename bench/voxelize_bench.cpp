// voxscene_bench_voxelize: voxelizeMesh against OpenVDB's own mesh-to-solid path on real
// catalog models (Sweet Home 3D .sh3f zips, or a converted CAD folder <id>/raw_model.obj).
// Per model: voxel size = largest bbox extent / resolution, origin = bbox min; every
// method single-threaded unless --threads; solid IoU voxel by voxel on the same box.
// Prints one table on stdout; progress on stderr; --json writes the per-model rows.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <zip.h>

#include "openvdb_reference.h"
#include "voxscene/error.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/util/runtime.h"
#include "voxscene/voxel/voxelizer.h"

namespace fs = std::filesystem;
using namespace voxscene;
using nlohmann::json;

namespace {

struct BenchOptions {
  std::string catalog_dir = "/usr/share/sweethome3d/furniture";
  std::string cad_dir;  // when set, read <id>/raw_model.obj instead of the catalogs
  int models = 72;      // 0 = all
  int resolution = 64;
  int threads = 1;
  int repeats = 3;
  float band = 0.87f;
  std::string json_path;
};

// One model to read: from a zip (catalog != "") or a plain OBJ path.
struct ModelRef {
  std::string catalog;  // .sh3f file name, empty for a CAD folder
  std::string id;       // entry path in the zip, or the CAD id
  fs::path obj;         // CAD: the OBJ; catalog: filled after extraction
};

// ---- Sweet Home 3D catalogs ---------------------------------------------------------

class ZipArchive {
 public:
  explicit ZipArchive(const fs::path& p) : path_(p.string()) {
    int err = 0;
    za_ = zip_open(path_.c_str(), ZIP_RDONLY, &err);
    if (!za_) {
      zip_error_t ze;
      zip_error_init_with_code(&ze, err);
      std::string msg = zip_error_strerror(&ze);
      zip_error_fini(&ze);
      throw IoError(path_ + ": cannot open zip: " + msg);
    }
  }
  ~ZipArchive() { zip_close(za_); }
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  bool has(const std::string& name) const { return zip_name_locate(za_, name.c_str(), 0) >= 0; }
  std::string read(const std::string& name) const {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat(za_, name.c_str(), 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE))
      throw IoError(path_ + ": no entry '" + name + "'");
    zip_file_t* f = zip_fopen(za_, name.c_str(), 0);
    if (!f) throw IoError(path_ + ": cannot open entry '" + name + "'");
    std::string buf(st.size, '\0');
    const zip_int64_t n = zip_fread(f, buf.data(), st.size);
    zip_fclose(f);
    if (n < 0 || zip_uint64_t(n) != st.size) throw IoError(path_ + ": short read of '" + name + "'");
    return buf;
  }

 private:
  std::string path_;
  zip_t* za_ = nullptr;
};

// model#N=/dir/name.obj lines of PluginFurnitureCatalog.properties, in N order.
std::vector<std::string> catalogModels(const ZipArchive& zip) {
  std::istringstream in(zip.read("PluginFurnitureCatalog.properties"));
  std::map<int, std::string> by_index;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("model#", 0) != 0) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const int idx = std::atoi(line.c_str() + 6);
    std::string value = line.substr(eq + 1);
    while (!value.empty() && value.front() == '/') value.erase(value.begin());
    if (!value.empty()) by_index[idx] = value;
  }
  std::vector<std::string> out;
  for (auto& [i, v] : by_index) out.push_back(v);
  return out;
}

// `quota` items of `n`, evenly spaced, deterministic.
std::vector<std::size_t> spread(std::size_t n, std::size_t quota) {
  std::vector<std::size_t> out;
  if (quota >= n) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < quota; ++i) out.push_back(std::size_t((i + 0.5) * double(n) / double(quota)));
  return out;
}

// Splits `total` over groups of the given sizes as evenly as possible (0 = all).
std::vector<std::size_t> quotas(const std::vector<std::size_t>& sizes, std::size_t total) {
  std::vector<std::size_t> q(sizes.size(), 0);
  if (total == 0) return sizes;
  std::size_t left = total;
  bool progress = true;
  while (left > 0 && progress) {
    progress = false;
    for (std::size_t g = 0; g < sizes.size() && left > 0; ++g)
      if (q[g] < sizes[g]) {
        ++q[g];
        --left;
        progress = true;
      }
  }
  return q;
}

std::vector<ModelRef> selectCatalogModels(const fs::path& dir, int n) {
  if (!fs::is_directory(dir)) throw IoError("catalog folder not found: " + dir.string());
  std::vector<fs::path> zips;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".sh3f") zips.push_back(e.path());
  std::sort(zips.begin(), zips.end());
  if (zips.empty()) throw IoError(dir.string() + ": no .sh3f catalog");
  std::vector<std::vector<std::string>> lists;
  std::vector<std::size_t> sizes;
  for (const auto& z : zips) {
    lists.push_back(catalogModels(ZipArchive(z)));
    sizes.push_back(lists.back().size());
  }
  const auto q = quotas(sizes, std::size_t(std::max(n, 0)));
  std::vector<ModelRef> out;
  for (std::size_t c = 0; c < zips.size(); ++c)
    for (std::size_t i : spread(lists[c].size(), q[c])) out.push_back({zips[c].filename().string(), lists[c][i], {}});
  return out;
}

std::vector<ModelRef> selectCadModels(const fs::path& dir, int n) {
  if (!fs::is_directory(dir)) throw IoError("CAD folder not found: " + dir.string());
  std::vector<ModelRef> all;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::is_regular_file(e.path() / "raw_model.obj"))
      all.push_back({"", e.path().filename().string(), e.path() / "raw_model.obj"});
  std::sort(all.begin(), all.end(), [](const ModelRef& a, const ModelRef& b) { return a.id < b.id; });
  if (all.empty()) throw IoError(dir.string() + ": no <id>/raw_model.obj");
  std::vector<ModelRef> out;
  for (std::size_t i : spread(all.size(), n <= 0 ? all.size() : std::size_t(n))) out.push_back(all[i]);
  return out;
}

// A temporary folder removed on exit.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "voxscene_bench_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw IoError("cannot create a temporary folder under " + tmpl);
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void writeFile(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), std::streamsize(bytes.size()));
  if (!f) throw IoError("cannot write " + p.string());
}

// Extracts the OBJ and the MTL files it names (textures are not needed) into `dst`.
fs::path extractModel(const ZipArchive& zip, const std::string& entry, const fs::path& dst) {
  const std::string obj = zip.read(entry);
  const fs::path obj_path = dst / fs::path(entry).filename();
  writeFile(obj_path, obj);
  const std::string dir = fs::path(entry).parent_path().string();
  std::istringstream in(obj);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("mtllib", 0) != 0) continue;
    std::string name = line.substr(6);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.front()))) name.erase(name.begin());
    const std::string full = dir.empty() ? name : dir + "/" + name;
    if (!name.empty() && zip.has(full)) writeFile(dst / name, zip.read(full));
  }
  return obj_path;
}

// ---- Measurement --------------------------------------------------------------------

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
// Nearest-rank percentile, p in [0,100].
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t rank = std::size_t(std::ceil(p / 100.0 * double(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

// Runs `f` `repeats` times; the median wall time in ms.
template <class F>
double medianMs(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    const auto t0 = Clock::now();
    f();
    t.push_back(msSince(t0));
  }
  return median(t);
}

struct MethodRow {
  double ms = 0;
  std::size_t solid = 0;
  std::size_t interior = 0;  // solid minus surface band
  double ms_openvdb = 0;     // OpenVDB references: the part spent in OpenVDB calls (last run)
  double iou_a = 0, iou_b = 0;
  bool near_empty() const { return solid > 0 && double(interior) < 0.05 * double(solid); }
};

struct ModelResult {
  ModelRef ref;
  std::size_t triangles = 0;
  float voxel_size = 0;
  glm::ivec3 dims{0};
  std::size_t box_voxels = 0;   // voxels of our output grid
  std::size_t bbox_voxels = 0;  // lattice voxels the model's bounds touch
  VoxelizeStats stats, stats_flood;
  MethodRow ours, ours_flood, a, b;
};

json rowJson(const MethodRow& r, std::size_t bbox_voxels) {
  return {{"ms", r.ms},          {"ms_openvdb", r.ms_openvdb}, {"solid", r.solid},  {"interior", r.interior}, {"iou_vs_a", r.iou_a},
          {"iou_vs_b", r.iou_b}, {"near_empty", r.near_empty()},
          {"bbox_solid_share", bbox_voxels ? double(r.solid) / double(bbox_voxels) : 0.0}};
}

json statsJson(const VoxelizeStats& s) {
  return {{"triangles", s.triangles},     {"surface_voxels", s.surface_voxels}, {"enclosed_voxels", s.enclosed_voxels},
          {"parity_voxels", s.parity_voxels}, {"solid_voxels", s.solid_voxels},  {"ms_band", s.ms_band},
          {"ms_fill", s.ms_fill},         {"ms_parity", s.ms_parity}, {"ms_bvh", s.ms_bvh}};
}

ModelResult measure(const ModelRef& ref, const Mesh& mesh, const BenchOptions& o) {
  ModelResult r;
  r.ref = ref;
  r.triangles = mesh.triangles.size();
  const Aabb bb = mesh.bounds();
  const glm::vec3 ext = bb.extent();
  const float largest = std::max({ext.x, ext.y, ext.z});
  if (!(largest > 0.f)) throw FormatError(ref.id + ": zero-size bounding box");
  Lattice lat;
  lat.voxel_size = largest / float(o.resolution);
  lat.origin = bb.lo;
  r.voxel_size = lat.voxel_size;
  {
    const glm::ivec3 lo = lat.indexOf(bb.lo), hi = lat.indexOf(bb.hi);
    const glm::ivec3 n = hi - lo + 1;
    r.bbox_voxels = std::size_t(n.x) * n.y * n.z;
  }

  VoxelizeOptions vopt;
  vopt.surface_band = o.band;
  VoxelizeOptions vflood = vopt;
  vflood.parity = false;

  OccupancyGrid ours, ours_flood, ga, gb;
  r.ours.ms = medianMs(o.repeats, [&] { ours = voxelizeMesh(mesh, lat, vopt, &r.stats); });
  r.ours_flood.ms = medianMs(o.repeats, [&] { ours_flood = voxelizeMesh(mesh, lat, vflood, &r.stats_flood); });
  r.dims = ours.dims;
  r.box_voxels = ours.size();

  bench::ReferenceStats sa, sb;
  r.a.ms = medianMs(o.repeats, [&] {
    ga = bench::referenceOccupancy(bench::ReferenceMethod::UdfFlood, mesh, lat, o.band, ours.lo, ours.dims, &sa);
  });
  r.b.ms = medianMs(o.repeats, [&] {
    gb = bench::referenceOccupancy(bench::ReferenceMethod::LevelSetInterior, mesh, lat, o.band, ours.lo, ours.dims,
                                   &sb);
  });

  auto fill = [&](MethodRow& row, const OccupancyGrid& g, std::size_t interior) {
    row.solid = bench::countSolid(g);
    row.interior = interior;
    row.iou_a = bench::overlap(g, ga).iou();
    row.iou_b = bench::overlap(g, gb).iou();
  };
  fill(r.ours, ours, r.stats.enclosed_voxels + r.stats.parity_voxels);
  fill(r.ours_flood, ours_flood, r.stats_flood.enclosed_voxels + r.stats_flood.parity_voxels);
  fill(r.a, ga, sa.interior_voxels);
  fill(r.b, gb, sb.interior_voxels);
  r.a.ms_openvdb = sa.ms_openvdb;
  r.b.ms_openvdb = sb.ms_openvdb;
  return r;
}

std::string cpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) return line.substr(line.find_first_not_of(" \t", c + 1));
    }
  return "unknown";
}

void printTable(const std::vector<ModelResult>& res, const BenchOptions& o, std::size_t skipped) {
  struct Col {
    const char* name;
    const MethodRow ModelResult::*row;
  };
  const Col cols[] = {{"ours (flood+parity)", &ModelResult::ours},
                      {"ours (flood only)", &ModelResult::ours_flood},
                      {"openvdb (a) udf+flood", &ModelResult::a},
                      {"openvdb (b) levelset+mask", &ModelResult::b}};
  std::size_t box_total = 0;
  for (const auto& r : res) box_total += r.box_voxels;

  std::printf("voxscene_bench_voxelize: %zu models (%zu skipped), resolution %d, band %.2f, threads %d, "
              "median of %d runs\n",
              res.size(), skipped, o.resolution, o.band, o.threads, o.repeats);
  std::printf("machine: nproc %u, %s\n", std::thread::hardware_concurrency(), cpuModel().c_str());
  std::printf("%-27s %9s %9s %10s %10s %10s %10s %11s %11s\n", "method", "med ms", "p90 ms", "Mvox/s", "IoU(a) med",
              "IoU(a) min", "IoU(b) med", "near-empty", "bbox solid");
  for (const auto& c : cols) {
    std::vector<double> ms, iou_a, iou_b, share;
    double total_ms = 0;
    std::size_t near = 0;
    for (const auto& r : res) {
      const MethodRow& m = r.*c.row;
      ms.push_back(m.ms);
      total_ms += m.ms;
      iou_a.push_back(m.iou_a);
      iou_b.push_back(m.iou_b);
      share.push_back(r.bbox_voxels ? double(m.solid) / double(r.bbox_voxels) : 0.0);
      near += m.near_empty();
    }
    const double mvox = total_ms > 0 ? double(box_total) / (total_ms * 1e3) : 0;
    std::printf("%-27s %9.2f %9.2f %10.1f %10.4f %10.4f %10.4f %7zu/%-3zu %11.3f\n", c.name, median(ms),
                percentile(ms, 90), mvox, median(iou_a), iou_a.empty() ? 0.0 : *std::min_element(iou_a.begin(), iou_a.end()),
                median(iou_b), near, res.size(), median(share));
  }
  std::vector<double> su_a, su_b;
  std::vector<double> ms_ours, ms_a, ms_b, iou;
  for (const auto& r : res) {
    su_a.push_back(r.a.ms / std::max(r.ours.ms, 1e-6));
    su_b.push_back(r.b.ms / std::max(r.ours.ms, 1e-6));
    ms_ours.push_back(r.ours.ms);
    ms_a.push_back(r.a.ms);
    ms_b.push_back(r.b.ms);
    iou.push_back(r.ours.iou_a);
  }
  const double med_ours = median(ms_ours);
  std::printf("speed-up of ours over (a): %.1fx (ratio of medians), %.1fx median per model, %.1fx min\n",
              med_ours > 0 ? median(ms_a) / med_ours : 0, median(su_a),
              su_a.empty() ? 0.0 : *std::min_element(su_a.begin(), su_a.end()));
  std::printf("speed-up of ours over (b): %.1fx (ratio of medians), %.1fx median per model, %.1fx min\n",
              med_ours > 0 ? median(ms_b) / med_ours : 0, median(su_b),
              su_b.empty() ? 0.0 : *std::min_element(su_b.begin(), su_b.end()));
  std::vector<double> vdb_a, vdb_b, ph_band, ph_fill, ph_par, ph_bvh;
  for (const auto& r : res) {
    vdb_a.push_back(r.a.ms_openvdb);
    vdb_b.push_back(r.b.ms_openvdb);
    ph_band.push_back(r.stats.ms_band);
    ph_fill.push_back(r.stats.ms_fill);
    ph_par.push_back(r.stats.ms_parity);
    ph_bvh.push_back(r.stats.ms_bvh);
  }
  std::printf("ours by phase (VoxelizeStats, median / p90 ms): band %.2f / %.2f, fill %.2f / %.2f, parity %.2f / %.2f (BVH build %.2f / %.2f)\n",
              median(ph_band), percentile(ph_band, 90), median(ph_fill), percentile(ph_fill, 90), median(ph_par),
              percentile(ph_par, 90), median(ph_bvh), percentile(ph_bvh, 90));
  std::printf("of which inside OpenVDB calls (median ms): (a) %.2f, (b) %.2f; the rest is the dense copy and "
              "flood fill\n",
              median(vdb_a), median(vdb_b));
  const bool g1 = med_ours <= 4.0, g2 = med_ours > 0 && median(ms_a) / med_ours >= 10 && median(ms_b) / med_ours >= 10,
             g3 = median(iou) >= 0.99;
  std::printf("goal: ours <= 4 ms median [%s]; >= 10x over (a) and (b) [%s]; IoU vs (a) >= 0.99 median [%s]\n",
              g1 ? "PASS" : "FAIL", g2 ? "PASS" : "FAIL", g3 ? "PASS" : "FAIL");
  std::printf("Mvox/s = voxels of our output box (bounds + 1 voxel margin) per second of the method; "
              "near-empty = interior (non-band) voxels < 5%% of solid; bbox solid = median solid voxels / "
              "voxels of the model's bounding box\n");

  // Where ours and (a) disagree most: the first thing to look at.
  std::vector<const ModelResult*> worst;
  for (const auto& r : res) worst.push_back(&r);
  std::sort(worst.begin(), worst.end(), [](auto* x, auto* y) { return x->ours.iou_a < y->ours.iou_a; });
  std::printf("lowest IoU ours vs (a):\n");
  for (std::size_t i = 0; i < std::min<std::size_t>(8, worst.size()); ++i) {
    const auto& r = *worst[i];
    std::printf("  %.4f  %s:%s  tris %zu  solid ours %zu (surf %zu encl %zu par %zu)  (a) %zu  (b) %zu  "
                "IoU flood-only vs (a) %.4f  (a) vs (b) %.4f\n",
                r.ours.iou_a, r.ref.catalog.empty() ? "cad" : r.ref.catalog.c_str(), r.ref.id.c_str(), r.triangles,
                r.ours.solid, r.stats.surface_voxels, r.stats.enclosed_voxels, r.stats.parity_voxels, r.a.solid,
                r.b.solid, r.ours_flood.iou_a, r.a.iou_b);
  }
}

int run(const BenchOptions& o) {
  if (o.resolution < 2) throw ConfigError("--resolution must be >= 2, got " + std::to_string(o.resolution));
  if (o.threads < 1) throw ConfigError("--threads must be >= 1, got " + std::to_string(o.threads));
  if (o.repeats < 1) throw ConfigError("--repeats must be >= 1, got " + std::to_string(o.repeats));
  applyRuntimeSettings(o.threads);  // malloc tuning: page faults are slow on these VMs
  tbb::global_control pin(tbb::global_control::max_allowed_parallelism, std::size_t(o.threads));
  bench::initOpenVdb();

  const bool cad = !o.cad_dir.empty();
  const std::vector<ModelRef> refs = cad ? selectCadModels(o.cad_dir, o.models) : selectCatalogModels(o.catalog_dir, o.models);
  spdlog::info("{} models selected from {}", refs.size(), cad ? o.cad_dir : o.catalog_dir);

  TempDir tmp;
  std::map<std::string, std::unique_ptr<ZipArchive>> zips;
  std::vector<ModelResult> results;
  std::size_t skipped = 0;
  const auto t_start = Clock::now();
  for (std::size_t k = 0; k < refs.size(); ++k) {
    ModelRef ref = refs[k];
    try {
      if (!cad) {
        auto& z = zips[ref.catalog];
        if (!z) z = std::make_unique<ZipArchive>(fs::path(o.catalog_dir) / ref.catalog);
        ref.obj = extractModel(*z, ref.id, tmp.path / std::to_string(k));
      }
      ObjReadReport rep;
      const Mesh mesh = readObj(ref.obj, &rep);
      if (!cad) fs::remove_all(tmp.path / std::to_string(k));
      results.push_back(measure(ref, mesh, o));
      const auto& r = results.back();
      spdlog::debug("{} tris {} dims {}x{}x{} ours {:.2f} ms (a) {:.2f} ms (b) {:.2f} ms IoU(a) {:.4f}", ref.id,
                    r.triangles, r.dims.x, r.dims.y, r.dims.z, r.ours.ms, r.a.ms, r.b.ms, r.ours.iou_a);
    } catch (const Error& e) {
      ++skipped;
      spdlog::warn("skipping {}: {}", ref.id, e.what());
    }
    if ((k + 1) % 10 == 0 || k + 1 == refs.size()) {
      const double s = msSince(t_start) / 1e3;
      const double rate = double(k + 1) / std::max(s, 1e-9);
      spdlog::info("{}/{} models, {:.1f} models/s, ETA {:.0f} s", k + 1, refs.size(), rate,
                   double(refs.size() - k - 1) / rate);
    }
  }
  if (results.empty()) throw Error("no model could be measured");

  printTable(results, o, skipped);

  if (!o.json_path.empty()) {
    json rows = json::array();
    for (const auto& r : results)
      rows.push_back({{"catalog", r.ref.catalog},
                      {"id", r.ref.id},
                      {"triangles", r.triangles},
                      {"voxel_size", r.voxel_size},
                      {"dims", {r.dims.x, r.dims.y, r.dims.z}},
                      {"box_voxels", r.box_voxels},
                      {"bbox_voxels", r.bbox_voxels},
                      {"ours", rowJson(r.ours, r.bbox_voxels)},
                      {"ours_flood_only", rowJson(r.ours_flood, r.bbox_voxels)},
                      {"openvdb_a", rowJson(r.a, r.bbox_voxels)},
                      {"openvdb_b", rowJson(r.b, r.bbox_voxels)},
                      {"stats", statsJson(r.stats)},
                      {"stats_flood_only", statsJson(r.stats_flood)}});
    json doc = {{"options",
                 {{"resolution", o.resolution}, {"band", o.band}, {"threads", o.threads}, {"repeats", o.repeats},
                  {"source", cad ? o.cad_dir : o.catalog_dir}}},
                {"machine", {{"nproc", std::thread::hardware_concurrency()}, {"cpu", cpuModel()}}},
                {"models", rows}};
    std::ofstream f(o.json_path);
    f << doc.dump(1) << "\n";
    if (!f) throw IoError("cannot write " + o.json_path);
    spdlog::info("wrote {}", o.json_path);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("bench"));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  BenchOptions o;
  std::string log_level = "info";
  CLI::App app{"voxscene_bench_voxelize: voxelizeMesh vs OpenVDB on real catalog models"};
  app.add_option("--catalog-dir", o.catalog_dir, "Folder of Sweet Home 3D .sh3f catalogs");
  app.add_option("--cad", o.cad_dir, "Converted CAD folder (<id>/raw_model.obj) instead of the catalogs");
  app.add_option("--models", o.models, "Models to measure, spread over the catalogs (0 = all)");
  app.add_option("--resolution", o.resolution, "Voxels along each model's largest extent");
  app.add_option("--threads", o.threads, "Threads for every method (TBB max_allowed_parallelism)");
  app.add_option("--band", o.band, "Surface band b, voxel units");
  app.add_option("--repeats", o.repeats, "Timed runs per method and model (median)");
  app.add_option("--json", o.json_path, "Write per-model rows here");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
    spdlog::set_level(spdlog::level::from_str(log_level));
    return run(o);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return 2;
  }
}
