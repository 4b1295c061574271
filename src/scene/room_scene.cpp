#include "voxscene/scene/room_scene.h"

namespace voxscene {

Mesh SceneObject::worldMesh() const {
  if (!mesh) return Mesh{};
  Mesh m = *mesh;
  m.transform(transform);
  return m;
}

}  // namespace voxscene
