#include <s4c/sim/offscreen_renderer.h>

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <s4c/controller/common.h>

namespace s4c::sim {
namespace {

OSMesaContext AsContext(void* p) { return static_cast<OSMesaContext>(p); }

std::string CameraList(const mjModel* m) {
  if (m->ncam == 0) return "(the model has no cameras)";
  std::string list;
  for (int i = 0; i < m->ncam; ++i) {
    const char* name = mj_id2name(m, mjOBJ_CAMERA, i);
    if (!list.empty()) list += ", ";
    list += (name != nullptr && name[0] != '\0') ? "'" + std::string(name) + "'"
                                                 : "#" + std::to_string(i) + " (unnamed)";
  }
  return list;
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width, int height)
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
  // mjr_makeContext reports GL failures through mju_error (which exits by default).
  mjr_makeContext(model_, &context_, mjFONTSCALE_150);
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

Image OffscreenRenderer::Render(const mjData* data, const std::string& camera) {
  const int cam_id = mj_name2id(model_, mjOBJ_CAMERA, camera.c_str());
  if (cam_id < 0) {
    throw Error("OffscreenRenderer::Render: the model has no camera '" + camera +
                "'; its cameras are: " + CameraList(model_));
  }
  MakeCurrent();
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = cam_id;
  // mjv_updateScene takes mjData* but only reads it (it fills the scene's geoms).
  mjv_updateScene(model_, const_cast<mjData*>(data), &option_, nullptr, &camera_, mjCAT_ALL,
                  &scene_);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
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
  return image;
}

}  // namespace s4c::sim
