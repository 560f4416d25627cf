#pragma once
// Headless rendering of a MuJoCo scene from one of the model's named cameras, through an OSMesa
// (software) OpenGL context; the PNG writer is in image.h. Used for scenario snapshots and videos.
//
// Linking: libmujoco, libOSMesa and libpng only (libmujoco itself links no GL; it dlsym()s GL
// entry points at mjr_makeContext). Never let libEGL into the process: MuJoCo's loader then
// takes EGL's entry points, finds no EGL context and calls mju_error, which prints "Press Enter
// to exit" and exits; the constructor detects libEGL and throws instead. libGL (glvnd) is not
// needed; it happened to work when tested, but keep it out too.

#include <s4c/sim/camera_check.h>
#include <s4c/sim/image.h>

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace s4c::sim {

/// Text drawn over a frame's top-left corner in two columns (MuJoCo's overlay font): `labels`
/// and `values`, lines separated by '\n' and paired by position. Empty: no overlay.
struct TextOverlay {
  std::string labels;
  std::string values;
  bool empty() const { return labels.empty() && values.empty(); }
};

/// Wall time a renderer spent per stage, summed over its frames [s] (steady clock).
struct RenderTimes {
  int frames = 0;
  double scene = 0;  ///< mjv_updateScene: the abstract scene from the state
  double draw = 0;   ///< mjr_render (with its shadow and reflection passes) and the overlay
  double read = 0;   ///< mjr_readPixels and the flip to top-row-first
};

/// Which of MuJoCo's extra rendering passes a renderer draws (mjvScene::flags).
struct RenderPasses {
  bool shadows = true;     ///< shadow maps of the lights with castshadow (one extra pass per light)
  bool reflections = true; ///< the floor's mirror image (materials with reflectance > 0): a second scene pass
  bool skybox = true;      ///< the skybox texture behind the scene
  int shadow_size = 0;     ///< shadow map size [px] (0: the model's <visual><quality shadowsize>)
};

/// Renders frames of one model, offscreen, with its own OSMesa context. Not real-time safe
/// (software rasterisation, allocations); one instance per thread, and the OpenGL context is
/// made current on the constructing thread (Render makes it current again before drawing).
class OffscreenRenderer {
 public:
  /// Maximum number of geoms in the abstract scene.
  static constexpr int kMaxGeom = 2000;

  /// Creates the OSMesa context and MuJoCo's rendering context for `model` (which must outlive
  /// the renderer), with a width x height pixel viewport and the given passes. Throws s4c::Error if width or height
  /// is not positive or exceeds the model's offscreen buffer (<visual><global offwidth
  /// offheight>), if libEGL is loaded into the process (see above), or if the OSMesa context
  /// cannot be created or made current. A GL failure inside mjr_makeContext itself goes to
  /// mju_error (MuJoCo's handler), not to an exception.
  OffscreenRenderer(const mjModel* model, int width, int height, const RenderPasses& passes = {});
  ~OffscreenRenderer();

  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;
  OffscreenRenderer(OffscreenRenderer&&) = delete;
  OffscreenRenderer& operator=(OffscreenRenderer&&) = delete;

  /// Renders state `data` (of the constructor's model) as seen from the model camera named
  /// `camera`, returning a width x height image, top row first. Throws s4c::Error if the model
  /// has no camera of that name (the message lists the cameras it has). `data` is not modified.
  Image Render(const mjData* data, const std::string& camera, const TextOverlay& overlay = {});

  /// Switches the shadow, reflection and skybox passes for the frames that follow (the shadow
  /// map's size stays the constructor's).
  void SetPasses(const RenderPasses& passes);

  /// Time spent so far, per stage.
  const RenderTimes& times() const { return times_; }

  /// Viewport width in pixels.
  int Width() const { return width_; }
  /// Viewport height in pixels.
  int Height() const { return height_; }

 private:
  void MakeCurrent();

  const mjModel* model_;
  int width_;
  int height_;
  void* osmesa_ = nullptr;               // OSMesaContext (kept opaque so GL/osmesa.h stays private)
  std::vector<unsigned char> buffer_;    // OSMesa colour buffer, RGBA, width_ x height_
  std::vector<unsigned char> readback_;  // mjr_readPixels output, RGB, bottom row first
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  RenderTimes times_;
};


}  // namespace s4c::sim
