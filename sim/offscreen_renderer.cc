#include <s4c/sim/offscreen_renderer.h>

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include <s4c/controller/common.h>

namespace s4c::sim {
namespace {

OSMesaContext AsContext(void* p) { return static_cast<OSMesaContext>(p); }

// mjr_makeContext loads MuJoCo's OpenGL entry points into the library's own globals; renderers
// created at once on several threads (a render worker per door run under -j) take turns there.
std::mutex& ContextMutex() {
  static std::mutex m;
  return m;
}

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width, int height, const RenderPasses& passes)
    : model_(model), width_(width), height_(height) {
  if (model_ == nullptr) throw Error("OffscreenRenderer: model is null");
  const int offwidth = model_->vis.global.offwidth;
  const int offheight = model_->vis.global.offheight;
  if (width <= 0 || height <= 0 || width > offwidth || height > offheight) {
    throw Error("OffscreenRenderer: requested " + std::to_string(width) + "x" +
                std::to_string(height) + " but the model's offscreen buffer is " +
                std::to_string(offwidth) + "x" + std::to_string(offheight) +
                " (raise <visual><global offwidth=.. offheight=..> in the MJCF)");
  }

  // MuJoCo's GL loader takes EGL's entry points whenever libEGL is in the process; it then finds
  // no current EGL context and calls mju_error (which, by default, waits for Enter and exits).
  if (dlsym(RTLD_DEFAULT, "eglGetProcAddress") != nullptr) {
    throw Error(
        "OffscreenRenderer: libEGL is loaded into this process, so MuJoCo would load OpenGL "
        "through EGL instead of OSMesa; link the program against libOSMesa but not libEGL");
  }

  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (ctx == nullptr) throw Error("OffscreenRenderer: OSMesaCreateContextExt failed");
  osmesa_ = ctx;
  buffer_.assign(static_cast<size_t>(width_) * height_ * 4, 0);
  readback_.assign(static_cast<size_t>(width_) * height_ * 3, 0);
  if (!OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    OSMesaDestroyContext(ctx);
    osmesa_ = nullptr;
    throw Error("OffscreenRenderer: OSMesaMakeCurrent failed for a " + std::to_string(width_) +
                "x" + std::to_string(height_) + " buffer");
  }

  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(model_, &scene_, kMaxGeom);
  SetPasses(passes);
  std::unique_lock<std::mutex> lock(ContextMutex());
  // mjr_makeContext sizes the shadow map from the model; a copy carries another size in.
  mjModel* resized = nullptr;
  if (passes.shadow_size > 0 && passes.shadow_size != model_->vis.quality.shadowsize) {
    resized = mj_copyModel(nullptr, model_);
    if (resized != nullptr) resized->vis.quality.shadowsize = passes.shadow_size;
  }
  // mjr_makeContext reports GL failures through mju_error (which exits by default).
  mjr_makeContext(resized != nullptr ? resized : model_, &context_, mjFONTSCALE_150);
  if (resized != nullptr) mj_deleteModel(resized);
  lock.unlock();
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    OSMesaDestroyContext(ctx);
    osmesa_ = nullptr;
    throw Error("OffscreenRenderer: MuJoCo could not select its offscreen framebuffer");
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  if (osmesa_ == nullptr) return;
  MakeCurrent();  // GL objects must be deleted in their own context
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  OSMesaDestroyContext(AsContext(osmesa_));
}

void OffscreenRenderer::MakeCurrent() {
  if (OSMesaGetCurrentContext() != AsContext(osmesa_)) {
    OSMesaMakeCurrent(AsContext(osmesa_), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_);
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  }
}

void OffscreenRenderer::SetPasses(const RenderPasses& passes) {
  scene_.flags[mjRND_SHADOW] = passes.shadows;
  scene_.flags[mjRND_REFLECTION] = passes.reflections;
  scene_.flags[mjRND_SKYBOX] = passes.skybox;
}

Image OffscreenRenderer::Render(const mjData* data, const std::string& camera, const TextOverlay& overlay) {
  CheckCamera(model_, camera);
  const auto t0 = std::chrono::steady_clock::now();
  MakeCurrent();
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = mj_name2id(model_, mjOBJ_CAMERA, camera.c_str());
  // mjv_updateScene takes mjData* but only reads it (it fills the scene's geoms).
  mjv_updateScene(model_, const_cast<mjData*>(data), &option_, nullptr, &camera_, mjCAT_ALL,
                  &scene_);
  const auto t1 = std::chrono::steady_clock::now();
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  if (!overlay.empty())
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay.labels.c_str(), overlay.values.c_str(), &context_);
  glFinish();  // the draw's time is its own, not the read-back's
  const auto t2 = std::chrono::steady_clock::now();
  mjr_readPixels(readback_.data(), nullptr, viewport, &context_);

  Image image;
  image.width = width_;
  image.height = height_;
  image.rgb.resize(readback_.size());
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int r = 0; r < height_; ++r) {  // MuJoCo's rows are bottom-up
    std::memcpy(image.rgb.data() + static_cast<size_t>(r) * row,
                readback_.data() + static_cast<size_t>(height_ - 1 - r) * row, row);
  }
  const auto t3 = std::chrono::steady_clock::now();
  ++times_.frames;
  times_.scene += Seconds(t0, t1);
  times_.draw += Seconds(t1, t2);
  times_.read += Seconds(t2, t3);
  return image;
}

}  // namespace s4c::sim
