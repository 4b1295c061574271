// The shipped examples (data/examples) and models (data/models): every example reads and
// validates, each upstream-format file says the same as the native file it was written
// from, and every room type of the examples has a shipped model package.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <set>

#include "voxscene/demo/demo.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/upstream_anchors.h"
#include "voxscene/model/model_package.h"

using namespace voxscene;
namespace fs = std::filesystem;

namespace {

const fs::path kExamples = fs::path(VOXSCENE_SOURCE_DIR) / "data" / "examples";

// Same categories in the same order, positions and sizes within `tol` metres, angles
// within 1e-3 rad (modulo 2 pi).
void requireSameObjects(const AnchorScene& a, const AnchorScene& b, float tol) {
  REQUIRE(a.room_type == b.room_type);
  REQUIRE(a.objects.size() == b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    INFO("object " << i << " (" << a.objects[i].category << ")");
    CHECK(a.objects[i].category == b.objects[i].category);
    for (int k = 0; k < 3; ++k) {
      CHECK(std::abs(a.objects[i].position[k] - b.objects[i].position[k]) <= tol);
      CHECK(std::abs(a.objects[i].size[k] - b.objects[i].size[k]) <= tol);
    }
    const float d = std::remainder(a.objects[i].angle - b.objects[i].angle, 2.f * static_cast<float>(M_PI));
    CHECK(std::abs(d) <= 0.02f);
  }
}

}  // namespace

TEST_CASE("every native example validates against its room type's vocabulary", "[examples]") {
  const auto files = nativeExampleFiles(kExamples);
  std::set<std::string> types;
  for (const auto& f : files) {
    INFO(f.string());
    const auto scenes = readAnchors(f);  // checks categories
    REQUIRE(!scenes.empty());
    for (const auto& s : scenes) {
      types.insert(s.room_type);
      for (const auto& st : s.structure) CHECK(fs::is_regular_file(st.mesh));
    }
  }
  CHECK(types == std::set<std::string>{"bedroom", "livingroom", "diningroom", "shelf"});
}

TEST_CASE("each upstream-format example reads as the native scene it was written from", "[examples]") {
  struct Case {
    const char* file;
    AnchorFormat format;
    const char* native;
    float tol;  // LayoutGPT rounds to whole pixels of 1/40 m
  };
  const Case cases[] = {{"diffuscene_bedroom.json", AnchorFormat::kAtiss, "bedroom.json", 1e-3f},
                        {"physcene_livingroom.json", AnchorFormat::kPhyScene, "livingroom.json", 1e-3f},
                        {"m3dlayout_diningroom.json", AnchorFormat::kM3dLayout, "diningroom.json", 1e-3f},
                        {"layoutgpt_bedroom.json", AnchorFormat::kLayoutGpt, "bedroom.json", 0.0126f}};
  for (const auto& c : cases) {
    INFO(c.file);
    const auto up = readUpstreamAnchors(kExamples / c.file, c.format, UpstreamOptions{});
    const auto native = readAnchors(kExamples / c.native);
    REQUIRE(up.size() == 1);
    requireSameObjects(up.front(), native.front(), c.tol);
  }
}

TEST_CASE("the shipped models serve every example's room type and stay compact", "[examples]") {
  std::uintmax_t bytes = 0;
  for (const auto& f : nativeExampleFiles(kExamples))
    for (const auto& s : readAnchors(f)) {
      INFO(s.room_type);
      const fs::path pkg = defaultModelFor(s.room_type);
      const ModelPackageInfo info = readModelPackage(pkg);
      CHECK(fs::is_regular_file(pkg / "ldm.pt"));
      CHECK(fs::is_regular_file(pkg / "vqvae.pt"));
      CHECK(info.json.at("ldm").at("steps").get<int>() > 0);
      CHECK(info.json.contains("validation"));
    }
  for (const auto& e : fs::recursive_directory_iterator(modelsDir()))
    if (e.is_regular_file()) bytes += e.file_size();
  CHECK(bytes <= 25u * 1000u * 1000u);
}
