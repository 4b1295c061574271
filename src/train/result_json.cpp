// The trainers' and evaluations' results as the commands print them: one home for the
// keys, so the CLI and scripts read the same names.
#include "voxscene/train/ldm_trainer.h"
#include "voxscene/train/vqvae_trainer.h"

namespace voxscene {

Json toJson(const VqvaeTrainResult& r) {
  return Json{{"first_step", r.first_step},
              {"last_step", r.last_step},
              {"interrupted", r.interrupted},
              {"train_blocks", r.train_blocks},
              {"parameters", r.parameters},
              {"seconds", r.seconds},
              {"steps_per_s", r.steps_per_s},
              {"samples_per_s", r.samples_per_s},
              {"loss", r.last.loss},
              {"accuracy", r.last.accuracy},
              {"sdf_l1", r.last.sdf_l1},
              {"perplexity", r.last.perplexity},
              {"codebook_perplexity", r.codebook_perplexity}};
}

Json toJson(const VqvaeEvalResult& r) {
  return Json{{"blocks", r.blocks},
              {"target_iou", r.target_iou},
              {"context_accuracy", r.context_accuracy},
              {"state_accuracy", r.state_accuracy},
              {"sdf_l1", r.sdf_l1},
              {"perplexity", r.perplexity},
              {"seconds", r.seconds}};
}

Json toJson(const LdmTrainResult& r) {
  return Json{{"first_step", r.first_step},     {"last_step", r.last_step},
              {"interrupted", r.interrupted},   {"train_blocks", r.train_blocks},
              {"parameters", r.parameters},     {"seconds", r.seconds},
              {"steps_per_s", r.steps_per_s},   {"samples_per_s", r.samples_per_s},
              {"loss", r.loss},                 {"val_loss", r.val_loss},
              {"latent_scale", r.latent_scale}};
}

Json toJson(const LdmEvalResult& r) {
  return Json{{"profile", r.profile},
              {"objects", r.objects},
              {"gt_iou", r.gt_iou},
              {"gt_iou_pooled", r.gt_iou_pooled},
              {"empty_rate", r.empty_rate},
              {"context_overlap", r.context_overlap},
              {"sampler", samplerName(r.sampler)},
              {"steps", r.steps},
              {"seconds", r.seconds},
              {"seconds_per_object", r.seconds_per_object}};
}

}  // namespace voxscene
