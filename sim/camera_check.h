#pragma once
// Whether a model has a named camera, apart from the OSMesa renderer (offscreen_renderer.h) so
// that a program drawing in a window of its own (the viewer, s4c-view) checks cameras without
// linking OSMesa.

#include <mujoco/mujoco.h>

#include <string>

namespace s4c::sim {

/// Throws s4c::Error (listing the model's cameras) unless `model` has a camera named `camera`.
void CheckCamera(const mjModel* model, const std::string& camera);

}  // namespace s4c::sim
