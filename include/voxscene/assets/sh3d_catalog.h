// Sweet Home 3D furniture catalogs (.sh3f): a zip holding PluginFurnitureCatalog.properties
// (Java .properties, ISO-8859-1 with \uXXXX escapes), LICENSE.TXT and one folder a model
// (OBJ + MTL + textures). This file reads the catalog's description and its files; the
// conversion into a CAD folder is assets/sh3d_import.h.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/io/zip_archive.h"

namespace voxscene {

// Parses Java .properties text: `key=value`, `key: value` or `key value`, `#`/`!`
// comments, trailing-backslash continuations, `\uXXXX` / `\t` / `\:` escapes. Bytes
// >= 0x80 are ISO-8859-1 and come back as UTF-8. Later duplicates win. `origin` names
// the text in errors (FormatError on a malformed \u escape).
std::map<std::string, std::string> parseJavaProperties(const std::string& text, const std::string& origin);

// One piece of furniture: the keys of PluginFurnitureCatalog.properties ending in `#N`.
struct Sh3dPiece {
  int index = 0;               // N
  std::string id;              // id#N, e.g. "Blend Swap CC-0#bed1" (unique across catalogs)
  std::string name;            // name#N
  std::string category;        // category#N (the catalog's, e.g. "Bedroom")
  std::string model;           // model#N: path inside the zip, leading '/' removed
  std::string creator;         // creator#N (may be empty)
  std::string license;         // license#N, else the catalog's license
  glm::vec3 size_cm{0.f};      // width#N (X), height#N (Y), depth#N (Z), centimetres, > 0
  float elevation_cm = 0.f;    // elevation#N (height of the bottom above the floor)
  // modelRotation#N: 3x3 matrix, row-major in the file; v' = R v is applied to the model's
  // vertices before they are scaled to size_cm (Sweet Home 3D's ModelManager convention).
  std::optional<glm::mat3> model_rotation;
};

// A piece whose keys are unusable (missing model or size, NaN, ...): skipped, with why.
struct Sh3dInvalidPiece {
  int index = 0;
  std::string id;
  std::string reason;
};

struct Sh3dCatalog {
  std::filesystem::path path;
  std::string id, name, license, provider;  // header keys (may be empty)
  std::vector<Sh3dPiece> pieces;            // in index order
  std::vector<Sh3dInvalidPiece> invalid;
};

// Writes every file entry of `archive` under `folder` (a zip path prefix without trailing
// '/'; "" = all) into `dest`, keeping relative paths; refuses entries escaping `dest`.
// Returns how many files were written.
std::size_t extractZipFolder(const ZipArchive& archive, const std::string& folder, const std::filesystem::path& dest);

// Reads the catalog description of an opened .sh3f. Throws FormatError (no
// PluginFurnitureCatalog.properties); bad pieces go to `invalid`, never throw.
Sh3dCatalog readSh3dCatalog(const ZipArchive& archive);

}  // namespace voxscene
