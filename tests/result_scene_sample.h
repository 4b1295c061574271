// A small result scene of every kind of object record (docs/formats.md §5): a placed
// double bed turned 90 degrees and a rejected nightstand. Shared by the objects.json
// tests and the fuzz seeds (fuzz/make_seeds.cpp), so both follow the format as it grows.
#pragma once

#include <glm/glm.hpp>

#include "voxscene/io/result_folder.h"

namespace voxscene::testing {

inline ResultScene sampleResultScene() {
  ResultScene s;
  s.scene_id = "Bedroom-803";
  s.room_type = "bedroom";
  s.voxel_size = 0.0375f;
  s.floor = {{-2.f, -1.5f}, {2.f, -1.5f}, {2.f, 1.5f}, {-2.f, 1.5f}};
  s.height = 2.6f;
  ResultObject a;
  a.index = 0;
  a.category = "double_bed";
  a.anchor = {{0.f, 0.5f, -0.5f}, {1.f, 0.5f, 1.1f}, 1.5f, ""};
  a.voxels = 1234;
  a.box = Box{{0.1f, 0.5f, -0.5f}, {0.9f, 0.5f, 1.f}, 1.5f, ""};
  a.asset = ResultAsset{"sh3d-bed1", "/tmp/cad/sh3d-bed1/raw_model.obj", 0.83f};
  glm::mat4 m(1.f);
  m[0][0] = 0.f, m[2][0] = 1.f, m[0][2] = -1.f, m[2][2] = 0.f;  // a yaw of 90 degrees
  m[3] = glm::vec4(0.1f, 0.f, -0.5f, 1.f);
  a.matrix = m;
  ResultObject b;
  b.index = 3;
  b.category = "nightstand";
  b.anchor = {{1.5f, 0.25f, -1.f}, {0.25f, 0.25f, 0.2f}, 0.f, ""};
  b.status = ResultStatus::kRejected;
  b.reason = "outside the floor";
  b.voxels = 0;
  s.objects = {a, b};
  return s;
}

}  // namespace voxscene::testing
