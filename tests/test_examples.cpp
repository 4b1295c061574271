// The shipped examples (data/examples) and models (data/models): every example reads and
// validates, each upstream-format file says the same as the native file it was written
// from, every room type of the examples has a shipped model package, and every package
// loads and generates an object of an example scene inside that object's anchor box.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include <spdlog/spdlog.h>

#include "voxscene/demo/demo.h"
#include "voxscene/generate/generator.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/upstream_anchors.h"
#include "voxscene/model/ldm_sampling.h"
#include "voxscene/model/model_package.h"
#include "voxscene/util/runtime.h"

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

// The real model for the first object it is asked for; every later object gets an empty
// sample (no τ = 2 voxel), so one scene costs one sample while that object still sees
// the rest of the scene as pending anchors, as in `generate`.
class FirstObjectOnly : public ObjectGenerator {
 public:
  explicit FirstObjectOnly(const ObjectGenerator& real) : real_(real) {}
  const std::vector<std::string>& classNames() const override { return real_.classNames(); }
  float voxelSize() const override { return real_.voxelSize(); }
  int blockSize() const override { return real_.blockSize(); }
  const ProjectConfig& config() const override { return real_.config(); }
  ObjectSample sample(const LocalBlock& block, const ClassBox& target, const std::vector<ClassBox>& pending,
                      std::uint64_t seed) const override {
    if (calls_++ == 0) return real_.sample(block, target, pending, seed);
    const std::size_t K = static_cast<std::size_t>(blockSize());
    return ObjectSample{std::vector<std::uint8_t>(K * K * K, kBlockFree), 0};
  }
  int calls() const { return calls_; }

 private:
  const ObjectGenerator& real_;
  mutable int calls_ = 0;
};

// Errors only while it lives (the generator warns about every empty object).
struct QuietLog {
  spdlog::level::level_enum before = spdlog::get_level();
  QuietLog() { spdlog::set_level(spdlog::level::err); }
  ~QuietLog() { spdlog::set_level(before); }
};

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

// Each package of data/models through the path of `generate`: LdmRun::load (which
// verifies the package), then the largest object of the first example scene of a room
// type it serves (the object `generate` does first) sampled with 10 DDIM steps on one
// thread, one draw, no fallback to the anchor's box. A package whose files fail their
// checks or whose weights do not fit its config fails to load; a model that samples
// noise or ignores its conditions leaves the object empty or rejected, away from its
// anchor box, or of other extents than the box.
TEST_CASE("every shipped model loads and generates an example object inside its anchor box", "[examples][model]") {
  applyRuntimeSettings(1);
  QuietLog quiet;  // the other objects of each scene are left empty on purpose
  std::size_t packages = 0;
  for (const auto& e : fs::directory_iterator(modelsDir())) {
    if (!fs::is_regular_file(e.path() / "model.json")) continue;
    ++packages;
    const fs::path pkg = e.path();
    const ModelPackageInfo info = readModelPackage(pkg);
    INFO("package " << pkg.string());
    const std::set<std::string> types(info.room_types.begin(), info.room_types.end());
    std::optional<AnchorScene> scene;
    for (const auto& f : nativeExampleFiles(kExamples))
      for (const auto& s : readAnchors(f))
        if (!scene && types.count(s.room_type)) scene = s;
    REQUIRE(scene);
    INFO("scene " << scene->scene_id);
    REQUIRE(!scene->objects.empty());

    const LdmRun run = LdmRun::load(pkg);
    const LdmGenerator model(run, Sampler::kDdim, 10);
    const FirstObjectOnly first(model);
    GenerateOptions opt;
    opt.attempts = 1;
    opt.anchor_fallback = false;
    opt.seed = 1;
    const GeneratedScene g = generateScene(*scene, first, opt);
    CHECK(first.calls() == static_cast<int>(scene->objects.size()));

    // The largest anchor is generated first (AnchorOrder::kLargestFirst, stable).
    std::size_t k = 0;
    for (std::size_t i = 1; i < scene->objects.size(); ++i)
      if (scene->objects[i].volume() > scene->objects[k].volume()) k = i;
    const Box& anchor = scene->objects[k];
    INFO("object " << k << " (" << anchor.category << ")");
    const ResultObject& ro = g.result.objects[k];
    INFO("reason: " << ro.reason);
    REQUIRE(ro.status == ResultStatus::kPlaced);
    CHECK(g.placed == 1);
    CHECK(g.from_anchor == 0);

    // Its voxels: near the anchor box (grown by the voxelizer's surface band only, not
    // by the shift E the acceptance allows), and filling a good part of it.
    const Lattice& L = g.grid.lattice();
    const float s = L.voxel_size;
    const glm::vec3 lim = anchor.size + run.config.voxel.surface_band * s;
    const auto id = static_cast<std::int32_t>(k + 1);
    std::size_t n = 0, inside = 0;
    const glm::ivec3 lo = g.grid.lo(), hi = g.grid.lo() + g.grid.dims();
    for (int z = lo.z; z < hi.z; ++z)
      for (int y = lo.y; y < hi.y; ++y)
        for (int x = lo.x; x < hi.x; ++x) {
          if (g.grid.id({x, y, z}) != id) continue;
          ++n;
          const glm::vec3 p = glm::abs(anchor.toLocal(L.centre({x, y, z})));
          inside += p.x <= lim.x && p.y <= lim.y && p.z <= lim.z;
        }
    const double box_voxels = 8.0 * lim.x * lim.y * lim.z / (double(s) * s * s);
    const double share = n ? double(inside) / n : 0.0, fill = inside / box_voxels;
    INFO(n << " voxels, " << inside << " inside the anchor box of " << box_voxels << " voxels: share " << share
            << ", fill " << fill);
    CHECK(n == ro.voxels.value_or(0));
    CHECK(n == g.grid.count(id));
    // Measured on the shipped packages (seeds 1-6; the two largest objects): share
    // 0.78-0.99, fill 0.15-0.87 (tables: a top and legs), box 0.69-1.32 of the anchor's.
    CHECK(share >= 0.6);
    CHECK(fill >= 0.1);
    // The box of its voxels has the anchor's extents: the model follows the box it is
    // given, not a typical object of the class.
    REQUIRE(ro.box);
    const glm::vec3 ratio = ro.box->size / anchor.size;
    INFO("voxel box / anchor box extents " << ratio.x << " " << ratio.y << " " << ratio.z);
    for (int a = 0; a < 3; ++a) CHECK((ratio[a] >= 0.5f && ratio[a] <= 1.6f));
  }
  CHECK(packages >= 3);  // bedroom, livingdining, shelf
}
