// Sweet Home 3D catalog reading and import. The .sh3f fixture is built at run time with
// libzip (a few hundred bytes), so no binary is committed.
#include <catch2/catch.hpp>

#include "test_scratch.h"
#include "test_zip.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <zip.h>

#include "voxscene/assets/sh3d_catalog.h"
#include "voxscene/assets/sh3d_import.h"
#include "voxscene/error.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/obj_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

using testzip::writeZip;

// A "bed" in Sweet Home 3D units and frame: a mattress 2 x 0.5 x 4 (x, y, z) and a tall
// headboard at the back (-Z), two materials. Catalog size: 160 x 100 x 210 cm.
const char* kBedObj = R"(mtllib bed.mtl
v -1 0 -2
v 1 0 -2
v 1 0.5 -2
v -1 0.5 -2
v -1 0 2
v 1 0 2
v 1 0.5 2
v -1 0.5 2
v -1 0.5 -2
v 1 0.5 -2
v 1 2 -2
v -1 2 -2
usemtl wood
f 1 2 3 4
f 5 8 7 6
f 1 5 6 2
f 4 3 7 8
usemtl cloth
f 9 10 11 12
)";
const char* kBedMtl = "newmtl wood\nKd 0.5 0.3 0.1\n\nnewmtl cloth\nKd 0.9 0.9 0.9\nd 0.5\n";

std::string fixtureProperties() {
  return "# a test catalog\n"
         "id=Test#Catalog\n"
         "name=Test\\u00e9 catalog\n"
         "license=Creative Commons Attribution 3.0\n"
         "\n"
         "id#1=Test#bed\n"
         "name#1=Bed \\\n"
         "    with headboard\n"
         "category#1=Bedroom\n"
         "model#1=/test/bed/bed.obj\n"
         "width#1=160\n"
         "depth#1=210\n"
         "height#1=100\n"
         "creator#1=Jane D\\u00f6e\n"
         "\n"
         "id#2=Test#ghost\n"
         "model#2=/test/ghost/ghost.obj\n"
         "width#2=10\ndepth#2=10\nheight#2=10\n"
         "\n"
         "id#3=Test#nan\n"
         "model#3=/test/nan/nan.obj\n"
         "width#3=10\ndepth#3=10\nheight#3=10\n"
         "\n"
         "id#4=Test#nosize\n"
         "model#4=/test/bed/bed.obj\n"
         "width#4=abc\ndepth#4=10\nheight#4=10\n"
         "\n"
         "id#5=Test#turned\n"
         "model#5=/test/bed/bed.obj\n"
         "width#5=210\ndepth#5=160\nheight#5=100\n"
         "modelRotation#5=0 0 1 0 1 0 -1 0 0\n"
         "\n"
         "! not classified\n"
         "id#6=Test#lamp\n"
         "model#6=/test/bed/bed.obj\n"
         "width#6=30\ndepth#6=30\nheight#6=150\n";
}

fs::path makeFixture(const fs::path& dir) {
  const fs::path cat = dir / "Test.sh3f";
  writeZip(cat, {{"PluginFurnitureCatalog.properties", fixtureProperties()},
                 {"test/bed/bed.obj", kBedObj},
                 {"test/bed/bed.mtl", kBedMtl},
                 // tinyobjloader reads "nan" as 0; an overflowing literal gives +inf.
                 {"test/nan/nan.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}});
  return cat;
}

Sh3dClassTable fixtureClasses() {
  Sh3dClassTable t;
  for (const char* id : {"Test#bed", "Test#ghost", "Test#nan", "Test#nosize", "Test#turned"}) {
    Sh3dClassEntry e;
    e.category = "King-size Bed";
    e.classified = true;
    e.atiss_class = "double_bed";
    t[id] = e;
  }
  Sh3dClassEntry lamp;
  lamp.category = "Floor Lamp";
  t["Test#lamp"] = lamp;
  return t;
}

// Mean z of the vertices in the top 15 % of the height: the headboard's side.
float topPartZ(const Mesh& m) {
  const Aabb b = m.bounds();
  double z = 0;
  int n = 0;
  for (const auto& v : m.vertices)
    if (v.y > b.lo.y + 0.85f * (b.hi.y - b.lo.y)) z += v.z, ++n;
  return n ? static_cast<float>(z / n) : 0.f;
}

}  // namespace

TEST_CASE("Java properties: escapes, continuations, comments, ISO-8859-1", "[sh3d]") {
  const std::string text = "# comment\n! also a comment\n"
                           "a=1\n"
                           "b : two words \n"
                           "c\\:d=e\\=f\n"
                           "long=one \\\n    two\\\n three\n"
                           "u=\\u00e9t\\u00E9\n"
                           "latin=caf\xe9\n"
                           "  spaced   value\n"
                           "empty=\n";
  const auto p = parseJavaProperties(text, "t.properties");
  CHECK(p.at("a") == "1");
  CHECK(p.at("b") == "two words ");
  CHECK(p.at("c:d") == "e=f");
  CHECK(p.at("long") == "one twothree");
  CHECK(p.at("u") == "\xc3\xa9t\xc3\xa9");
  CHECK(p.at("latin") == "caf\xc3\xa9");
  CHECK(p.at("spaced") == "value");
  CHECK(p.at("empty").empty());
  CHECK(p.size() == 8);
  CHECK_THROWS_AS(parseJavaProperties("x=\\u12\n", "bad.properties"), FormatError);
}

TEST_CASE("model ids are stable and filesystem-safe", "[sh3d]") {
  CHECK(sh3dModelId("Blend Swap CC-0#bed1") == "sh3d-blend-swap-cc-0-bed1");
  CHECK(sh3dModelId("Kator Legaz#cafe-chair") == "sh3d-kator-legaz-cafe-chair");
  CHECK(sh3dModelId("Scopia#a/b\\c:d") == "sh3d-scopia-a-b-c-d");
}

TEST_CASE("catalog reading keeps valid pieces and lists the invalid ones", "[sh3d]") {
  ScratchDir scratch("sh3d_read");
  const fs::path& dir = scratch.path;
  ZipArchive archive(makeFixture(dir));
  const Sh3dCatalog cat = readSh3dCatalog(archive);
  CHECK(cat.id == "Test#Catalog");
  CHECK(cat.name == "Test\xc3\xa9 catalog");
  REQUIRE(cat.pieces.size() == 5);
  REQUIRE(cat.invalid.size() == 1);
  CHECK(cat.invalid[0].id == "Test#nosize");
  CHECK_THAT(cat.invalid[0].reason, Catch::Contains("width/height/depth#4"));
  const Sh3dPiece& bed = cat.pieces[0];
  CHECK(bed.id == "Test#bed");
  CHECK(bed.name == "Bed with headboard");
  CHECK(bed.model == "test/bed/bed.obj");
  CHECK(bed.creator == "Jane D\xc3\xb6" "e");
  CHECK(bed.license == "Creative Commons Attribution 3.0");
  CHECK(bed.size_cm == glm::vec3(160.f, 100.f, 210.f));
  CHECK_FALSE(bed.model_rotation.has_value());
  const Sh3dPiece& turned = cat.pieces[3];
  REQUIRE(turned.model_rotation.has_value());
  // Row-major in the file: first row (0 0 1) maps z into x.
  CHECK((*turned.model_rotation * glm::vec3(0.f, 0.f, 1.f)) == glm::vec3(1.f, 0.f, 0.f));

  std::ofstream(dir / "junk.sh3f") << "this is no zip";
  CHECK_THROWS_AS(ZipArchive(dir / "junk.sh3f"), FormatError);  // there, but no zip
  writeZip(dir / "empty.sh3f", {{"README", "x"}});
  CHECK_THROWS_AS(readSh3dCatalog(ZipArchive(dir / "empty.sh3f")), FormatError);
}

TEST_CASE("canonicalisation scales to the catalog size, centres and floors the model", "[sh3d]") {
  ScratchDir scratch("sh3d_canon");
  const fs::path& dir = scratch.path;
  std::ofstream(dir / "bed.obj") << kBedObj;
  std::ofstream(dir / "bed.mtl") << kBedMtl;
  const Mesh raw = readObj(dir / "bed.obj");
  Sh3dPiece p;
  p.id = "Test#bed";
  p.size_cm = {160.f, 100.f, 210.f};
  const Mesh m = canonicalizeSh3dModel(raw, p);
  const Aabb b = m.bounds();
  CHECK(b.lo.x == Approx(-0.8f));
  CHECK(b.hi.x == Approx(0.8f));
  CHECK(b.lo.y == Approx(0.f).margin(1e-6));
  CHECK(b.hi.y == Approx(1.f));
  CHECK(b.lo.z == Approx(-1.05f));
  CHECK(b.hi.z == Approx(1.05f));
  CHECK(topPartZ(m) < -1.f);  // headboard stays at the back (-Z): front is +Z
  CHECK(m.materials.size() == 2);

  // Rotated: R maps z -> x, so the 4-long axis becomes the width; the headboard ends at +X.
  p.model_rotation = glm::transpose(glm::mat3(0, 0, 1, 0, 1, 0, -1, 0, 0));
  p.size_cm = {210.f, 100.f, 160.f};
  const Mesh r = canonicalizeSh3dModel(raw, p);
  CHECK(r.bounds().extent().x == Approx(2.1f));
  CHECK(r.bounds().extent().z == Approx(1.6f));

  Mesh bad = raw;
  bad.vertices[0].x = std::nanf("");
  CHECK_THROWS_AS(canonicalizeSh3dModel(bad, p), FormatError);
}

TEST_CASE("import writes a CAD folder, skips bad models and keeps earlier entries", "[sh3d]") {
  ScratchDir scratch("sh3d_import");
  const fs::path& dir = scratch.path;
  const fs::path cat = makeFixture(dir);
  std::ofstream(dir / "junk.sh3f") << "this is no zip";
  const fs::path out = dir / "cad";
  fs::create_directories(out);
  // An earlier entry of another source must survive.
  writeJsonFileAtomic(out / "model_info.json", Json::array({Json{{"model_id", "other-1"}, {"category", "Desk"}}}));

  Sh3dImportOptions opt;
  opt.out_dir = out;
  opt.classes = fixtureClasses();
  const Sh3dImportReport rep = importSh3dCatalogs({cat, dir / "junk.sh3f"}, opt);
  REQUIRE(rep.catalogs.size() == 2);
  const auto& r = rep.catalogs[0];
  CHECK(r.models == 6);
  CHECK(r.imported == 2);  // bed, turned
  CHECK(r.unclassified == 1);
  CHECK(r.skipped.at("invalid catalog entry") == 1);
  CHECK(r.skipped.at("model file missing in zip") == 1);
  CHECK(r.skipped.at("OBJ unreadable, empty or non-finite") == 1);
  CHECK(r.per_class.at("double_bed") == 2);
  CHECK(rep.catalogs[1].skipped.at("unreadable zip") == 1);
  CHECK_THAT(rep.toString(), Catch::Contains("Test"));

  const fs::path bed = out / "sh3d-test-bed";
  REQUIRE(fs::is_regular_file(bed / "raw_model.obj"));
  REQUIRE(fs::is_regular_file(bed / "model.mtl"));
  const Mesh m = readObj(bed / "raw_model.obj");
  CHECK(m.bounds().extent().x == Approx(1.6f));
  CHECK(m.bounds().extent().y == Approx(1.f));
  CHECK(m.bounds().extent().z == Approx(2.1f));
  REQUIRE(m.materials.size() == 2);
  CHECK(m.materials[0].diffuse.r == Approx(0.5f));
  CHECK(m.materials[1].opacity == Approx(0.5f));

  const Json info = readJsonFile(out / "model_info.json");
  REQUIRE(info.size() == 3);
  CHECK(info[0]["model_id"] == "other-1");
  const Json& e = info[1];
  CHECK(e["model_id"] == "sh3d-test-bed");
  CHECK(e["category"] == "King-size Bed");
  CHECK(e["super-category"].is_null());
  CHECK(e["source_id"] == "Test#bed");
  CHECK(e["catalog"] == "Test");
  CHECK(e["creator"] == "Jane D\xc3\xb6" "e");
  std::stringstream attribution;
  attribution << std::ifstream(out / "ATTRIBUTION.md").rdbuf();
  CHECK_THAT(attribution.str(), Catch::Contains("sh3d-test-bed") && Catch::Contains("Jane D"));

  // A rerun with every model replaces in place: no duplicate, no leftover temporary.
  opt.only_classified = false;
  const Sh3dImportReport again = importSh3dCatalogs({cat}, opt);
  CHECK(again.catalogs[0].imported == 3);
  CHECK(again.catalogs[0].per_class.at("(none)") == 1);
  const Json info2 = readJsonFile(out / "model_info.json");
  CHECK(info2.size() == 4);
  CHECK(info2[3]["category"] == "Floor Lamp");
  for (const auto& d : fs::directory_iterator(out)) CHECK(d.path().filename().string()[0] != '.');
}

TEST_CASE("the project's class table maps Sweet Home 3D ids to 3D-FUTURE categories", "[sh3d]") {
  const Sh3dClassTable t = readSh3dClassTable(defaultSh3dClassTablePath());
  CHECK(t.size() >= 800);
  CHECK(*t.at("Blend Swap CC-0#bed1").category == "King-size Bed");
  CHECK(t.at("Blend Swap CC-0#bed1").classified);
  CHECK(*t.at("Kator Legaz#glass-dining-table").category == "Dining Table");
  CHECK_FALSE(t.at("Scopia#rattanSofa").classified);  // outdoor
}

TEST_CASE("CLI: assets import-sh3d on the fixture", "[sh3d][cli]") {
  ScratchDir scratch("sh3d_cli");
  const fs::path& dir = scratch.path;
  const fs::path cat = makeFixture(dir);
  const std::string cmd = std::string(VOXSCENE_BINARY) + " -q assets import-sh3d " + cat.string() + " --out " +
                          (dir / "cad").string() + " > " + (dir / "summary.txt").string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(fs::is_regular_file(dir / "cad" / "model_info.json"));
  // One JSON result on stdout (the table goes to stderr).
  const Json summary = readJsonFile(dir / "summary.txt");
  // The project's class table knows none of the fixture's ids: all are unclassified
  // but the one of no size.
  REQUIRE(summary.at("catalogs").size() == 1);
  const Json& test = summary.at("catalogs")[0];
  CHECK(test.at("catalog") == "Test");
  CHECK(test.at("models") == 6);
  CHECK(test.at("unclassified") == 5);
  CHECK(summary.at("imported") == 0);
}
