// Converts Sweet Home 3D furniture catalogs (assets/sh3d_catalog.h) into a CAD folder in
// the 3D-FUTURE layout (docs/formats.md §3), so that retrieval treats them like 3D-FUTURE:
//   <out>/model_info.json          JSON list {model_id, super-category, category, style,
//                                  theme, material, name, creator, license, catalog, source_id}
//   <out>/<model_id>/raw_model.obj metres, canonical frame (width X, height Y, depth Z,
//                                  front +Z), bounding box = catalog size, centred in x/z,
//                                  bottom at y = 0
//   <out>/<model_id>/model.mtl     per-material diffuse colours (textures are dropped)
//   <out>/ATTRIBUTION.md           every model under an attribution licence (CC-BY)
// The category written is the one configs/sh3d_classes.json gives the catalog id, a real
// 3D-FUTURE (or shelf) category that the class tables of configs/classes/ map to a class.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "voxscene/assets/sh3d_catalog.h"
#include "voxscene/geometry/mesh.h"

namespace voxscene {

// One row of configs/sh3d_classes.json ("models": {catalog id: entry}).
struct Sh3dClassEntry {
  std::optional<std::string> category;  // 3D-FUTURE category to write; nullopt = null
  bool classified = false;              // the category maps to an ATISS or shelf class
  std::string atiss_class, small_class; // for reference ("" = none)
  bool outdoor = false;
};
using Sh3dClassTable = std::map<std::string, Sh3dClassEntry>;

// Reads configs/sh3d_classes.json. Throws IoError / FormatError naming file and key.
Sh3dClassTable readSh3dClassTable(const std::filesystem::path& path);
// The project's copy: <source dir>/configs/sh3d_classes.json.
std::filesystem::path defaultSh3dClassTablePath();
// Where Debian's sweethome3d-furniture installs its catalogs.
inline constexpr const char* kSh3dFurnitureDir = "/usr/share/sweethome3d/furniture";
// Every <dir>/*.sh3f, sorted (empty when there is no such folder).
std::vector<std::filesystem::path> sh3dCatalogsIn(const std::filesystem::path& dir);
// sh3dCatalogsIn(kSh3dFurnitureDir).
std::vector<std::filesystem::path> defaultSh3dCatalogs();

// Stable, filesystem-safe model id from a catalog id: "sh3d-" + the lower-case id with
// every run of characters outside [a-z0-9._] replaced by one '-', none trailing
// ("Blend Swap CC-0#bed1" -> "sh3d-blend-swap-cc-0-bed1"). Ids equal up to case collide;
// the importer skips the second one.
std::string sh3dModelId(const std::string& catalog_id);

// Maps a model as stored in the catalog into the canonical frame, in metres: applies
// piece.model_rotation (v' = R v), then scales each axis so that the bounding box is
// piece.size_cm / 100 (width X, height Y, depth Z), centres it in x and z and puts its
// bottom at y = 0. Sweet Home 3D models face +Z once rotated, as ours do, so no extra
// turn is needed. Unused vertices are removed. An axis of zero extent is left unscaled.
// Throws FormatError when the mesh has no triangle or a non-finite vertex.
Mesh canonicalizeSh3dModel(const Mesh& raw, const Sh3dPiece& piece);

struct Sh3dImportOptions {
  std::filesystem::path out_dir;
  Sh3dClassTable classes;
  bool only_classified = true;  // skip models whose category bears no class
};

struct Sh3dCatalogReport {
  std::string catalog;                              // file stem, e.g. "BlendSwap-CC-0"
  std::size_t models = 0;                           // pieces listed, valid or not
  std::size_t imported = 0;
  std::size_t unclassified = 0;                     // left out by only_classified
  // reason -> count of failures; a catalog that cannot be opened or has no properties
  // counts once ("unreadable zip", "catalog properties missing or malformed").
  std::map<std::string, std::size_t> skipped;
  std::map<std::string, std::size_t> per_class;     // atiss/small class -> imported count
  std::size_t skippedTotal() const;
};

struct Sh3dImportReport {
  std::vector<Sh3dCatalogReport> catalogs;
  double seconds = 0;
  // A fixed-width table: one row a catalog, then the per-class counts.
  std::string toString() const;
};

// Imports every catalog into options.out_dir. Each model folder is staged under a
// temporary name and renamed into place; model_info.json (merged with the entries of
// models already there) and ATTRIBUTION.md are written atomically at the end, so a
// failure never loses what a previous run wrote. A catalog or model that cannot be read
// is logged and counted as skipped, never thrown; IoError only when out_dir is unusable.
Sh3dImportReport importSh3dCatalogs(const std::vector<std::filesystem::path>& catalogs,
                                    const Sh3dImportOptions& options);

}  // namespace voxscene
