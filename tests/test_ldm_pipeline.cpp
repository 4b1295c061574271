// The real path on the tiny 3D-FRONT fixture, end to end with tiny models: voxelize ->
// blocks -> train-vqvae -> train-ldm (resume, refusal of another config) -> eval-ldm ->
// generate. Numbers are meaningless at this size; the plumbing is what is tested.
#include <catch2/catch.hpp>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_scratch.h"
#include "tiny_blocks_fixture.h"
#include "voxscene/blocks/block_shard.h"
#include "voxscene/blocks/blocks_job.h"
#include "voxscene/error.h"
#include "voxscene/generate/generate_job.h"
#include "voxscene/model/model_package.h"
#include "voxscene/io/json_io.h"
#include "voxscene/io/result_folder.h"
#include "voxscene/train/ldm_trainer.h"
#include "voxscene/train/vqvae_trainer.h"
#include "voxscene/util/runtime.h"
#include "voxscene/voxel/vdb_io.h"
#include "voxscene/voxel/voxelize_job.h"

using namespace voxscene;
namespace fs = std::filesystem;

TEST_CASE("LDM pipeline on the tiny fixture: train, resume, refuse, evaluate, generate", "[ldm][pipeline]") {
  applyRuntimeSettings();
  ScratchDir scratch("ldm_pipeline");
  const fs::path& root = scratch.path;

  const ProjectConfig cfg = testing::tinyModelsConfig();
  const auto [room, br] = testing::makeTinyBlocks(root, cfg);

  VqvaeTrainOptions vt;
  vt.config = cfg;
  vt.data = root / "blocks";
  vt.out = root / "vq";
  vt.steps = 2;
  vt.batch = 2;
  trainVqvae(vt);

  LdmTrainOptions lt;
  lt.config = cfg;
  lt.data = root / "blocks";
  lt.vqvae = root / "vq";
  lt.out = root / "ldm";
  lt.steps = 3;
  lt.batch = 2;
  const LdmTrainResult a = trainLdm(lt);
  CHECK(a.last_step == 3);
  CHECK(a.latent_scale > 0.f);
  CHECK(std::isfinite(a.loss));
  CHECK(fs::exists(root / "ldm" / "checkpoint.pt"));
  lt.resume = true;
  lt.steps = 4;
  CHECK(trainLdm(lt).first_step == 3);
  LdmTrainOptions other = lt;
  other.config.ldm.base_channels = 16;
  CHECK_THROWS_WITH(trainLdm(other), Catch::Contains("ldm.base_channels"));
  other = lt;
  other.config.ldm.anchor_shift = false;
  CHECK_THROWS_WITH(trainLdm(other), Catch::Contains("ldm.anchor_shift"));
  // Training learns: a fresh run of 200 steps on these blocks ends with a mean loss of
  // its last 50 steps below that of its first 50 (log.jsonl, one line per 50). Seeds are
  // fixed; measured 0.77 -> 0.66 (seeds 1, 2: 0.74 -> 0.62, 0.79 -> 0.65).
  {
    LdmTrainOptions fit = lt;
    fit.resume = false;
    fit.out = root / "ldm_fit";
    fit.steps = 200;
    fit.config.ldm.learning_rate = 2e-3f;
    fit.config.ldm.log_every = 50;
    fit.config.ldm.checkpoint_every = 1000;
    const LdmTrainResult f = trainLdm(fit);
    std::vector<double> losses;
    std::ifstream log(root / "ldm_fit" / "log.jsonl");
    for (std::string line; std::getline(log, line);) losses.push_back(parseJson(line, "log.jsonl").at("loss").get<double>());
    REQUIRE(losses.size() == 4);
    INFO("mean loss per 50 steps: " << losses[0] << ", " << losses[1] << ", " << losses[2] << ", " << losses[3]);
    CHECK(f.loss == Approx(losses.back()));
    CHECK(losses.back() < 0.95 * losses.front());
  }
  LdmEvalOptions eo;
  eo.run = root / "ldm";
  eo.data = root / "blocks";
  eo.split = "train";
  eo.profile = "exact";
  const LdmEvalResult er = evalLdm(eo);
  CHECK(er.objects == br.blocks);
  // A 4-step model promises no quality; what eval-ldm must be is a count and a
  // repeatable measurement: the empty share a whole number of objects, and the same
  // numbers from a second evaluation (seeded noise, masks and anchors).
  const double empties = er.empty_rate * static_cast<double>(er.objects);
  CHECK(empties == Approx(std::round(empties)).margin(1e-9));
  CHECK(er.gt_iou_pooled >= 0.0);
  CHECK(er.gt_iou_pooled <= 1.0);
  const LdmEvalResult repeated = evalLdm(eo);
  CHECK(repeated.gt_iou == er.gt_iou);
  CHECK(repeated.gt_iou_pooled == er.gt_iou_pooled);
  CHECK(repeated.empty_rate == er.empty_rate);
  CHECK(repeated.context_overlap == er.context_overlap);
  // What eval-ldm and train-ldm print: one key a field, the sampler by name.
  const Json ej = toJson(er);
  CHECK(ej.at("objects").get<std::size_t>() == er.objects);
  CHECK(ej.at("profile") == "exact");
  CHECK(ej.at("sampler") == samplerName(er.sampler));
  CHECK(ej.at("gt_iou").get<double>() == er.gt_iou);
  CHECK(toJson(a).at("latent_scale").get<float>() == a.latent_scale);
  eo.profile = "no-such-profile";
  eo.noise_profiles = fs::path(VOXSCENE_SOURCE_DIR) / "configs" / "noise_profiles.json";
  CHECK_THROWS_AS(evalLdm(eo), ConfigError);

  // generate with the real (tiny) model at the room's own boxes.
  AnchorScene scene;
  scene.scene_id = "tiny";
  scene.room_type = "bedroom";
  scene.height = 2.6f;
  glm::vec2 lo(1e9f), hi(-1e9f);
  for (const auto& o : room.objects) {
    Box b = o.box;
    b.category = o.category;
    scene.objects.push_back(b);
    lo = glm::min(lo, glm::vec2(b.position.x, b.position.z) - 1.f);
    hi = glm::max(hi, glm::vec2(b.position.x, b.position.z) + 1.f);
  }
  scene.floor = {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}};
  GenerateJobOptions go;
  go.out = root / "gen";
  go.model = root / "ldm";
  const GenerateJobResult gr = runGenerateJob({scene}, go);
  CHECK(gr.generated == 1);
  CHECK(gr.placed + gr.empty + gr.rejected == scene.objects.size());
  const ResultScene res = readResultObjects(root / "gen" / "tiny");
  REQUIRE(res.objects.size() == scene.objects.size());
  const InstanceGrid layout = readInstanceGridVdb(root / "gen" / "tiny" / "layout.vdb");
  for (const auto& o : res.objects) {
    CHECK(o.voxels.value_or(0) == layout.count(o.index + 1));
    if (o.status != ResultStatus::kPlaced) CHECK(!o.reason.empty());
  }
  // Same seed, same layout (a second run into another folder).
  go.out = root / "gen2";
  runGenerateJob({scene}, go);
  const InstanceGrid again = readInstanceGridVdb(root / "gen2" / "tiny" / "layout.vdb");
  CHECK(again.ids().data == layout.ids().data);
  // Two workers give every scene the layout one worker gives it.
  AnchorScene second = scene;
  second.scene_id = "tiny2";
  go.out = root / "gen3";
  go.jobs = 2;
  CHECK(runGenerateJob({scene, second}, go).generated == 2);
  CHECK(readInstanceGridVdb(root / "gen3" / "tiny" / "layout.vdb").ids().data == layout.ids().data);

  // A model package (float16 weights only) generates like the run it was exported from,
  // and is found by room type where no --model is given.
  ExportModelOptions xo;
  xo.ldm_run = root / "ldm";
  xo.out = root / "models" / "tiny_bedroom";
  xo.room_types = {"bedroom"};
  const Json info = exportModelPackage(xo);
  CHECK(info.at("ldm").at("steps").get<int>() == 4);
  CHECK(info.at("vqvae").at("steps").get<int>() == 2);
  CHECK(info.at("ldm").at("training").contains("records"));
  CHECK(fs::file_size(xo.out / "ldm.pt") < fs::file_size(root / "ldm" / "checkpoint.pt") / 3);
  CHECK(defaultModelFor("bedroom", root / "models") == xo.out);
  CHECK_THROWS_WITH(defaultModelFor("shelf", root / "models"), Catch::Contains("tiny_bedroom (bedroom)"));
  go.out = root / "gen4";
  go.jobs = 1;
  go.model = xo.out;
  CHECK(runGenerateJob({scene}, go).generated == 1);
  const InstanceGrid packaged = readInstanceGridVdb(root / "gen4" / "tiny" / "layout.vdb");
  std::size_t same = 0, n = packaged.ids().data.size();
  for (std::size_t i = 0; i < n; ++i) same += packaged.ids().data[i] == layout.ids().data[i];
  CHECK(same >= n * 99 / 100);  // float16 rounding may move a few voxels, not the layout
}
