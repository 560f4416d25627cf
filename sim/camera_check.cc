#include <s4c/sim/camera_check.h>

#include <s4c/controller/common.h>

namespace s4c::sim {
namespace {

std::string CameraList(const mjModel* m) {
  if (m->ncam == 0) return "(the model has no cameras)";
  std::string list;
  for (int i = 0; i < m->ncam; ++i) {
    const char* name = mj_id2name(m, mjOBJ_CAMERA, i);
    if (!list.empty()) list += ", ";
    list += (name != nullptr && name[0] != '\0') ? "'" + std::string(name) + "'" : "#" + std::to_string(i) + " (unnamed)";
  }
  return list;
}

}  // namespace

void CheckCamera(const mjModel* model, const std::string& camera) {
  if (mj_name2id(model, mjOBJ_CAMERA, camera.c_str()) < 0)
    throw Error("OffscreenRenderer::Render: the model has no camera '" + camera + "'; its cameras are: " + CameraList(model));
}

}  // namespace s4c::sim
