// `voxscene assets <tool>`: CAD database tools. Nested subcommands: import-sh3d, index.
#include <iostream>
#include <memory>

#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "voxscene/assets/sh3d_import.h"
#include "voxscene/error.h"
#include "voxscene/io/atomic_file.h"
#include "voxscene/io/output_guard.h"
#include "voxscene/io/future_db.h"
#include "voxscene/retrieve/asset_index.h"

namespace voxscene::cli {

namespace {

struct ImportSh3dFlags {
  std::vector<std::string> catalogs;
  std::string out;
  std::string classes;
  bool only_classified = true;
};

void runImportSh3d(const ImportSh3dFlags& f) {
  std::vector<std::filesystem::path> catalogs(f.catalogs.begin(), f.catalogs.end());
  if (catalogs.empty()) catalogs = defaultSh3dCatalogs();
  if (catalogs.empty())
    throw ConfigError("import-sh3d: no catalog given and none in /usr/share/sweethome3d/furniture "
                      "(install sweethome3d-furniture)");
  Sh3dImportOptions opt;
  opt.out_dir = f.out;
  opt.only_classified = f.only_classified;
  const std::filesystem::path classes = f.classes.empty() ? defaultSh3dClassTablePath() : std::filesystem::path(f.classes);
  opt.classes = readSh3dClassTable(classes);
  spdlog::info("import-sh3d: {} catalogs -> {} (classes {}, {} entries, only classified: {})", catalogs.size(),
               opt.out_dir.string(), classes.string(), opt.classes.size(), opt.only_classified);
  const Sh3dImportReport report = importSh3dCatalogs(catalogs, opt);
  std::cerr << report.toString();  // the table for the eye; the result on stdout
  Json j = {{"out", opt.out_dir.string()}, {"seconds", report.seconds}, {"catalogs", Json::array()}};
  std::size_t imported = 0;
  for (const auto& c : report.catalogs) {
    j["catalogs"].push_back(Json{{"catalog", c.catalog},
                                 {"models", c.models},
                                 {"imported", c.imported},
                                 {"unclassified", c.unclassified},
                                 {"skipped", c.skipped},
                                 {"per_class", c.per_class}});
    imported += c.imported;
  }
  j["imported"] = imported;
  std::cout << j.dump() << "\n";
}

}  // namespace

Action setupAssets(CLI::App& sub, const CommonOptions& common) {
  sub.require_subcommand(1);
  auto flags = std::make_shared<ImportSh3dFlags>();
  CLI::App* imp = sub.add_subcommand("import-sh3d", "Convert Sweet Home 3D catalogs (.sh3f) into a CAD folder");
  imp->add_option("catalogs", flags->catalogs,
                  "Catalogs (default: every /usr/share/sweethome3d/furniture/*.sh3f)")
      ->check(CLI::ExistingFile);
  imp->add_option("--out", flags->out, "Output CAD folder (3D-FUTURE layout)")->required();
  imp->add_option("--classes", flags->classes, "Model id -> category table (default configs/sh3d_classes.json)");
  imp->add_flag("--only-classified,!--all-models", flags->only_classified,
                "Write only models whose category maps to a class (default on; --all-models writes every model)");
  auto index_future = std::make_shared<std::string>(), index_out = std::make_shared<std::string>();
  CLI::App* idx = sub.add_subcommand("index", "Build the retrieval index of a CAD folder (unit-space grids at K_A^3)");
  idx->add_option("--future", *index_future, "3D-FUTURE-format CAD folder")->required();
  idx->add_option("--out", *index_out, "Index file to write")->required();
  return [flags, imp, idx, index_future, index_out, &common] {
    if (imp->parsed()) {
      guardOutput(flags->out, OutputKind::kCad, {flags->catalogs.begin(), flags->catalogs.end()});
      runImportSh3d(*flags);
    }
    if (idx->parsed()) {
      guardOutput(*index_out, OutputKind::kAssetIndex, {*index_future});
      const ProjectConfig cfg = resolveConfig(common);
      const FutureDatabase db = FutureDatabase::open(*index_future);
      AssetIndexBuildReport rep;
      const AssetIndex index = AssetIndex::build(db, cfg, common.threads, &rep);
      index.save(*index_out);
      Json j = toJson(rep);
      j["out"] = *index_out;
      j["resolution"] = index.resolution();
      j["key"] = index.key();
      std::cout << j.dump() << "\n";
    }
  };
}

}  // namespace voxscene::cli
