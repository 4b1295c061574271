#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "test_meshes.h"
#include "test_scratch.h"
#include "voxscene/error.h"
#include "voxscene/io/gltf_io.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

// A unit cube whose first 6 triangles use material 0 (red) and the others material 1
// (half-transparent blue): already grouped, so the round trip keeps triangle order.
Mesh twoMaterialCube() {
  Mesh m = testmesh::box({-0.5f, 0.f, -0.5f}, {0.5f, 1.f, 0.5f});
  m.materials = {{"red", {1.f, 0.f, 0.f}, 1.f}, {"blue", {0.f, 0.25f, 1.f}, 0.5f}};
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.triangle_material[i] = i < 6 ? 0 : 1;
  return m;
}

Mesh tetrahedron() {
  Mesh m;
  m.vertices = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, {0.f, 0.f, 1.f}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.triangle_material = {0, 0, 0, 0};
  m.materials = {{"green", {0.1f, 0.9f, 0.2f}, 1.f}};
  return m;
}

void requireSameMesh(const Mesh& a, const Mesh& b) {
  REQUIRE(a.vertices.size() == b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) CHECK(a.vertices[i][k] == Approx(b.vertices[i][k]).margin(1e-6));
  REQUIRE(a.triangles.size() == b.triangles.size());
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    CHECK(a.triangles[i] == b.triangles[i]);
    CHECK(a.triangle_material[i] == b.triangle_material[i]);
  }
  REQUIRE(a.materials.size() == b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    CHECK(a.materials[i].name == b.materials[i].name);
    for (int k = 0; k < 3; ++k) CHECK(a.materials[i].diffuse[k] == Approx(b.materials[i].diffuse[k]).margin(1e-6));
    CHECK(a.materials[i].opacity == Approx(b.materials[i].opacity).margin(1e-6));
  }
}

}  // namespace

TEST_CASE("GLB round-trips nodes, meshes, materials and transforms", "[gltf]") {
  ScratchDir scratch("gltf_roundtrip");
  const fs::path& dir = scratch.path;
  glm::mat4 t = glm::translate(glm::mat4(1.f), glm::vec3(1.5f, 0.25f, -2.f));
  t = glm::rotate(t, 0.7f, glm::vec3(0.f, 1.f, 0.f));
  t = glm::scale(t, glm::vec3(2.f, 1.f, 0.5f));
  const std::vector<GltfNode> nodes = {{"0_double_bed", twoMaterialCube(), glm::mat4(1.f)},
                                       {"1_nightstand", tetrahedron(), t}};
  const fs::path glb = dir / "scene.glb";
  writeGlb(glb, nodes);
  REQUIRE(fs::is_regular_file(glb));
  {
    std::ifstream f(glb, std::ios::binary);
    char magic[4];
    f.read(magic, 4);
    CHECK(std::string(magic, 4) == "glTF");
  }
  // No temporary file is left beside the output.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);

  const std::vector<GltfNode> back = readGltf(glb);
  REQUIRE(back.size() == 2);
  for (std::size_t n = 0; n < 2; ++n) {
    CHECK(back[n].name == nodes[n].name);
    requireSameMesh(back[n].mesh, nodes[n].mesh);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) CHECK(back[n].transform[c][r] == Approx(nodes[n].transform[c][r]).margin(1e-6));
  }
}

TEST_CASE("GLB writer groups triangles by material and skips empty meshes", "[gltf]") {
  ScratchDir scratch("gltf_groups");
  const fs::path& dir = scratch.path;
  Mesh m = twoMaterialCube();
  // Interleave materials: the reader sees them grouped in order of first use.
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.triangle_material[i] = static_cast<int>(i % 2);
  m.triangle_material[0] = -1;
  writeGlb(dir / "a.glb", {{"cube", m, glm::mat4(1.f)}, {"floor", Mesh{}, glm::mat4(1.f)}});
  const auto back = readGltf(dir / "a.glb");
  REQUIRE(back.size() == 1);  // the empty node has no mesh
  const Mesh& b = back[0].mesh;
  REQUIRE(b.triangles.size() == 12);
  CHECK(b.triangle_material[0] == -1);
  CHECK(b.triangles[0] == m.triangles[0]);
  CHECK(b.triangles[1] == m.triangles[1]);   // first use of material 1 ("blue")
  CHECK(b.triangles[7] == m.triangles[2]);   // material 0 ("red") comes after the 6 blue ones
  CHECK(b.materials.size() == 2);
  CHECK(b.surfaceArea() == Approx(m.surfaceArea()));
}

TEST_CASE("glTF reader composes node transforms down the hierarchy", "[gltf]") {
  ScratchDir scratch("gltf_hierarchy");
  const fs::path& dir = scratch.path;
  // A hand-written .gltf: parent (translation) -> child (scale, holding a triangle).
  const std::string gltf = R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "parent", "translation": [1, 2, 3], "children": [1]},
              {"name": "child", "scale": [2, 2, 2], "rotation": [0, 0.7071068, 0, 0.7071068], "mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]
  })";
  std::ofstream(dir / "h.gltf") << gltf;
  const auto back = readGltf(dir / "h.gltf");
  REQUIRE(back.size() == 1);
  CHECK(back[0].name == "child");
  REQUIRE(back[0].mesh.triangles.size() == 1);
  CHECK(back[0].mesh.triangles[0] == glm::ivec3(0, 1, 2));
  CHECK(back[0].mesh.triangle_material[0] == -1);
  // (1,0,0) -> scale 2 -> rotate 90° about +Y -> (0,0,-2) -> translate -> (1,2,1).
  const glm::vec4 p = back[0].transform * glm::vec4(back[0].mesh.vertices[1], 1.f);
  CHECK(p.x == Approx(1.f).margin(1e-6));
  CHECK(p.y == Approx(2.f).margin(1e-6));
  CHECK(p.z == Approx(1.f).margin(1e-6));
}

TEST_CASE("glTF errors name the file", "[gltf]") {
  ScratchDir scratch("gltf_errors");
  const fs::path& dir = scratch.path;
  CHECK_THROWS_AS(readGltf(dir / "missing.glb"), IoError);
  std::ofstream(dir / "bad.glb") << "not a glb";
  CHECK_THROWS_WITH(readGltf(dir / "bad.glb"), Catch::Contains("bad.glb"));
  Mesh m = tetrahedron();
  m.vertices[0].x = std::nanf("");
  CHECK_THROWS_AS(writeGlb(dir / "nan.glb", {{"t", m, glm::mat4(1.f)}}), FormatError);
  CHECK_FALSE(fs::exists(dir / "nan.glb"));
}
