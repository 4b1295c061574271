#include "voxscene/assets/sh3d_import.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include <spdlog/spdlog.h>

#include "voxscene/error.h"
#include "voxscene/io/class_table.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"
#include "voxscene/util/text.h"

namespace voxscene {
namespace fs = std::filesystem;

namespace {

std::string optionalString(const Json& obj, const std::string& key, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return {};
  if (!it->is_string()) throw FormatError(where + "." + key + ": expected a string or null");
  return it->get<std::string>();
}

bool optionalBool(const Json& obj, const std::string& key, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return false;
  if (!it->is_boolean()) throw FormatError(where + "." + key + ": expected true or false");
  return it->get<bool>();
}

// Removes vertices no triangle uses (they may be NaN and would spoil the bounds).
Mesh compacted(const Mesh& in) {
  Mesh out;
  out.materials = in.materials;
  out.triangle_material = in.triangle_material;
  std::vector<int> remap(in.vertices.size(), -1);
  out.triangles.reserve(in.triangles.size());
  for (const auto& t : in.triangles) {
    glm::ivec3 n;
    for (int k = 0; k < 3; ++k) {
      int& r = remap[t[k]];
      if (r < 0) {
        r = static_cast<int>(out.vertices.size());
        out.vertices.push_back(in.vertices[t[k]]);
      }
      n[k] = r;
    }
    out.triangles.push_back(n);
  }
  return out;
}

bool isAttributionLicence(const std::string& licence) {
  const std::string l = asciiLower(licence);
  return l.find("attribution") != std::string::npos || l.find("cc-by") != std::string::npos ||
         l.find("cc by") != std::string::npos;
}


Json readExistingModelInfo(const fs::path& path) {
  if (!fs::exists(path)) return Json::array();
  Json j = readJsonFile(path);
  if (!j.is_array()) throw FormatError(path.string() + ": expected a JSON list (docs/formats.md §3)");
  return j;
}

std::string attributionMarkdown(const Json& info) {
  std::ostringstream md;
  md << "# Attribution\n\n"
     << "Models below are under a licence that requires attribution. They come from the Sweet Home 3D\n"
     << "furniture catalogs (Debian package sweethome3d-furniture), converted by `voxscene assets\n"
     << "import-sh3d` (rescaled, re-centred, textures dropped).\n\n"
     << "| model_id | name | creator | licence | catalog | source id |\n"
     << "|---|---|---|---|---|---|\n";
  auto cell = [](const Json& e, const char* k) {
    std::string s = e.contains(k) && e[k].is_string() ? e[k].get<std::string>() : "";
    std::replace(s.begin(), s.end(), '|', '/');
    return s;
  };
  for (const auto& e : info)
    if (e.is_object() && e.contains("license") && e["license"].is_string() &&
        isAttributionLicence(e["license"].get<std::string>()))
      md << "| " << cell(e, "model_id") << " | " << cell(e, "name") << " | " << cell(e, "creator") << " | "
         << cell(e, "license") << " | " << cell(e, "catalog") << " | " << cell(e, "source_id") << " |\n";
  return md.str();
}

}  // namespace

Sh3dClassTable readSh3dClassTable(const fs::path& path) {
  const Json j = readJsonFile(path);
  const std::string where = path.string();
  const Json& models = requireKey(j, "models", where);
  if (!models.is_object()) throw FormatError(where + ".models: expected an object");
  Sh3dClassTable table;
  for (const auto& [id, e] : models.items()) {
    const std::string w = where + ".models[\"" + id + "\"]";
    if (!e.is_object()) throw FormatError(w + ": expected an object");
    Sh3dClassEntry entry;
    const std::string cat = optionalString(e, "category", w);
    if (!cat.empty()) entry.category = cat;
    entry.classified = optionalBool(e, "classified", w);
    entry.atiss_class = optionalString(e, "atiss_class", w);
    entry.small_class = optionalString(e, "small_class", w);
    entry.outdoor = optionalBool(e, "outdoor", w);
    if (entry.classified && !entry.category) throw FormatError(w + ": classified but category is null");
    table.emplace(id, std::move(entry));
  }
  return table;
}

fs::path defaultSh3dClassTablePath() { return configsDir() / "sh3d_classes.json"; }

std::vector<fs::path> defaultSh3dCatalogs() { return sh3dCatalogsIn(kSh3dFurnitureDir); }

std::vector<fs::path> sh3dCatalogsIn(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".sh3f") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string sh3dModelId(const std::string& catalog_id) {
  std::string id = "sh3d-";
  for (unsigned char c : catalog_id) {
    c = static_cast<unsigned char>(std::tolower(c));
    const bool safe = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    const char out = safe ? static_cast<char>(c) : '-';
    if (out == '-' && id.back() == '-') continue;
    id += out;
  }
  while (id.size() > 5 && (id.back() == '-' || id.back() == '.')) id.pop_back();
  return id;
}

Mesh canonicalizeSh3dModel(const Mesh& raw, const Sh3dPiece& piece) {
  if (raw.empty()) throw FormatError(piece.id + ": model has no triangle");
  Mesh mesh = compacted(raw);
  for (const auto& v : mesh.vertices)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw FormatError(piece.id + ": model has a non-finite vertex");
  if (piece.model_rotation)
    for (auto& v : mesh.vertices) v = *piece.model_rotation * v;
  const Aabb box = mesh.bounds();
  const glm::vec3 extent = box.extent();
  const glm::vec3 target = piece.size_cm / 100.f;
  glm::vec3 scale;
  for (int k = 0; k < 3; ++k) scale[k] = extent[k] > 0.f ? target[k] / extent[k] : 1.f;
  const glm::vec3 c = box.centre();
  for (auto& v : mesh.vertices) {
    v = (v - glm::vec3(c.x, box.lo.y, c.z)) * scale;
  }
  return mesh;
}

std::size_t Sh3dCatalogReport::skippedTotal() const {
  std::size_t n = 0;
  for (const auto& [r, c] : skipped) n += c;
  return n;
}

std::string Sh3dImportReport::toString() const {
  std::ostringstream s;
  s << std::left << std::setw(18) << "catalog" << std::right << std::setw(8) << "models" << std::setw(10)
    << "imported" << std::setw(14) << "unclassified" << std::setw(9) << "skipped" << "\n";
  Sh3dCatalogReport total;
  total.catalog = "total";
  auto row = [&](const Sh3dCatalogReport& r) {
    s << std::left << std::setw(18) << r.catalog << std::right << std::setw(8) << r.models << std::setw(10)
      << r.imported << std::setw(14) << r.unclassified << std::setw(9) << r.skippedTotal() << "\n";
  };
  for (const auto& r : catalogs) {
    row(r);
    total.models += r.models;
    total.imported += r.imported;
    total.unclassified += r.unclassified;
    for (const auto& [k, v] : r.skipped) total.skipped[k] += v;
    for (const auto& [k, v] : r.per_class) total.per_class[k] += v;
  }
  row(total);
  s << "\nskipped by reason:\n";
  for (const auto& r : catalogs)
    for (const auto& [reason, n] : r.skipped) s << "  " << std::left << std::setw(18) << r.catalog << n << "  " << reason << "\n";
  s << "\nimported per class (all catalogs):\n";
  for (const auto& [cls, n] : total.per_class) s << "  " << std::left << std::setw(24) << cls << n << "\n";
  s << "\nimported per class and catalog:\n";
  for (const auto& r : catalogs) {
    s << "  " << r.catalog << ":";
    for (const auto& [cls, n] : r.per_class) s << " " << cls << "=" << n;
    s << "\n";
  }
  s << "\ntime: " << std::fixed << std::setprecision(1) << seconds << " s\n";
  return s.str();
}

namespace {

struct ImportContext {
  const Sh3dImportOptions& options;
  fs::path work_dir;
  std::set<std::string> model_ids;  // taken in this run
  std::map<std::string, Json> info; // model_id -> model_info entry written in this run
};

// Converts one piece; returns the skip reason ("" when imported).
std::string importPiece(ImportContext& ctx, const ZipArchive& archive, const std::string& catalog_name,
                        const Sh3dPiece& piece, const Sh3dClassEntry& cls) {
  const std::string model_id = sh3dModelId(piece.id);
  if (!ctx.model_ids.insert(model_id).second) return "model id collision";
  const fs::path model_path(piece.model);
  const std::string ext = model_path.extension().string();
  if (ext != ".obj" && ext != ".OBJ") return "unsupported model format (" + ext + ")";
  if (!archive.contains(piece.model)) return "model file missing in zip";

  // Extract the model's folder (OBJ, MTL; textures too, harmless) and read it.
  const fs::path work = ctx.work_dir / model_id;
  fs::remove_all(work);
  const std::string folder = model_path.parent_path().generic_string();
  try {
    if (folder.empty())
      writeFileAtomic(work / model_path.filename(), archive.read(piece.model));
    else
      extractZipFolder(archive, folder, work);
  } catch (const Error& e) {
    fs::remove_all(work);
    spdlog::warn("skip {} ({}): {}", piece.id, catalog_name, e.what());
    return "model files unreadable in zip";
  }
  Mesh mesh;
  try {
    ObjReadReport rep;
    mesh = readObj(work / model_path.filename(), &rep);
    if (rep.dropped_triangles)
      spdlog::debug("{}: dropped {} degenerate or non-finite triangles", piece.id, rep.dropped_triangles);
    mesh = canonicalizeSh3dModel(mesh, piece);
  } catch (const Error& e) {
    fs::remove_all(work);
    spdlog::warn("skip {} ({}): {}", piece.id, catalog_name, e.what());
    return "OBJ unreadable, empty or non-finite";
  }
  fs::remove_all(work);

  // Stage the folder, then rename it into place.
  const fs::path dest = ctx.options.out_dir / model_id;
  writeFolderAtomically(dest, [&](const fs::path& staged) {
    writeObj(staged / "model.obj", mesh);  // model.obj + model.mtl (mtllib model.mtl)
    fs::rename(staged / "model.obj", staged / "raw_model.obj");
  });

  Json e;
  e["model_id"] = model_id;
  e["super-category"] = nullptr;
  e["category"] = cls.category ? Json(*cls.category) : Json(nullptr);
  e["style"] = nullptr;
  e["theme"] = nullptr;
  e["material"] = nullptr;
  e["name"] = piece.name;
  e["creator"] = piece.creator;
  e["license"] = piece.license;
  e["catalog"] = catalog_name;
  e["source_id"] = piece.id;
  ctx.info[model_id] = std::move(e);
  return {};
}

Sh3dCatalogReport importCatalog(ImportContext& ctx, const fs::path& path) {
  Sh3dCatalogReport report;
  report.catalog = path.stem().string();
  std::unique_ptr<ZipArchive> archive;
  Sh3dCatalog cat;
  try {
    archive = std::make_unique<ZipArchive>(path);
  } catch (const Error& e) {
    spdlog::error("skip catalog {}: {}", path.string(), e.what());
    report.skipped["unreadable zip"] = 1;
    return report;
  }
  try {
    cat = readSh3dCatalog(*archive);
  } catch (const Error& e) {
    spdlog::error("skip catalog {}: {}", path.string(), e.what());
    report.skipped["catalog properties missing or malformed"] = 1;
    return report;
  }
  report.models = cat.pieces.size() + cat.invalid.size();
  for (const auto& bad : cat.invalid) {
    spdlog::warn("skip {}: {}", bad.id.empty() ? "#" + std::to_string(bad.index) : bad.id, bad.reason);
    ++report.skipped["invalid catalog entry"];
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  const std::size_t total = cat.pieces.size();
  for (const auto& piece : cat.pieces) {
    ++done;
    auto it = ctx.options.classes.find(piece.id);
    const Sh3dClassEntry cls = it == ctx.options.classes.end() ? Sh3dClassEntry{} : it->second;
    if (ctx.options.only_classified && !cls.classified) {
      ++report.unclassified;
      continue;
    }
    const std::string reason = importPiece(ctx, *archive, report.catalog, piece, cls);
    if (!reason.empty()) {
      if (reason.rfind("OBJ", 0) != 0 && reason.rfind("model files", 0) != 0) spdlog::warn("skip {} ({}): {}", piece.id, report.catalog, reason);
      ++report.skipped[reason];
    } else {
      ++report.imported;
      const std::string c = !cls.classified ? "(none)" : !cls.atiss_class.empty() ? cls.atiss_class : cls.small_class;
      ++report.per_class[c];
    }
    if (done % 25 == 0 || done == total) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      spdlog::info("{}: {}/{} models ({} imported, {:.1f} models/s)", report.catalog, done, total, report.imported,
                   s > 0 ? done / s : 0.0);
    }
  }
  return report;
}

}  // namespace

Sh3dImportReport importSh3dCatalogs(const std::vector<fs::path>& catalogs, const Sh3dImportOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw IoError("cannot create " + options.out_dir.string() + ": " + ec.message());
  // Read the previous model_info first: a malformed one stops the run before any change.
  const fs::path info_path = options.out_dir / "model_info.json";
  Json merged = readExistingModelInfo(info_path);

  ImportContext ctx{options, temporaryPathFor(options.out_dir / "sh3d-work"), {}, {}};
  Sh3dImportReport report;
  try {
    for (const auto& path : catalogs) report.catalogs.push_back(importCatalog(ctx, path));
  } catch (...) {
    fs::remove_all(ctx.work_dir, ec);
    throw;
  }
  fs::remove_all(ctx.work_dir, ec);

  // Keep entries of models this run did not write; replace the others in place.
  Json out = Json::array();
  for (auto& e : merged) {
    if (e.is_object() && e.contains("model_id") && e["model_id"].is_string()) {
      auto it = ctx.info.find(e["model_id"].get<std::string>());
      if (it != ctx.info.end()) {
        out.push_back(it->second);
        ctx.info.erase(it);
        continue;
      }
    }
    out.push_back(e);
  }
  for (auto& [id, e] : ctx.info) out.push_back(e);
  writeJsonFileAtomic(info_path, out);
  writeFileAtomic(options.out_dir / "ATTRIBUTION.md", attributionMarkdown(out));
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace voxscene
