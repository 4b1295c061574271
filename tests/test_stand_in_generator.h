// Stand-ins for the LDM that make generation testable without a trained model: the
// bedroom classes, the default config's voxel and block, and a sample() that marks the
// block voxels a test's rule picks. Also the tests' square bedroom of anchors.
#pragma once

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "voxscene/config.h"
#include "voxscene/generate/generator.h"
#include "voxscene/io/anchors.h"
#include "voxscene/io/class_table.h"
#include "voxscene/voxel/room_voxelizer.h"

namespace voxscene::testing {

class StandInGenerator : public ObjectGenerator {
 public:
  StandInGenerator() {
    names_ = ClassTable::load("bedroom").classes();
    names_.push_back(kStructureClass);
  }
  const std::vector<std::string>& classNames() const override { return names_; }
  float voxelSize() const override { return cfg_.voxel.voxel_size; }
  int blockSize() const override { return cfg_.block.size; }
  const ProjectConfig& config() const override { return cfg_; }

 protected:
  // The block with every voxel marked kBlockTarget where on(p, {a, y, c}, state) holds:
  // p the voxel centre from the block centre (metres), state the voxel's input state.
  template <class Rule>
  ObjectSample markTarget(const LocalBlock& block, Rule on) const {
    const int K = block.size;
    const float s = voxelSize();
    ObjectSample out;
    out.state = block.state;
    for (int c = 0; c < K; ++c)
      for (int y = 0; y < K; ++y)
        for (int a = 0; a < K; ++a) {
          const glm::vec3 p = (glm::vec3(a, y, c) - glm::vec3(K / 2.f - 0.5f)) * s;
          const std::size_t i = block.offset(a, y, c);
          if (on(p, glm::ivec3(a, y, c), block.state[i])) out.state[i] = kBlockTarget;
        }
    out.target_voxels = static_cast<std::size_t>(std::count(out.state.begin(), out.state.end(), kBlockTarget));
    return out;
  }

  ProjectConfig cfg_;
  std::vector<std::string> names_;
};

// A bedroom of anchors on the square floor [-half, half]^2, 2.6 m high.
inline AnchorScene squareBedroom(const std::string& id, float half, std::vector<Box> objects) {
  AnchorScene a;
  a.scene_id = id;
  a.room_type = "bedroom";
  a.floor = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  a.height = 2.6f;
  a.objects = std::move(objects);
  return a;
}

}  // namespace voxscene::testing
