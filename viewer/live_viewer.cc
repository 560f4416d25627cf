#include <s4c/viewer/live_viewer.h>

#define GLFW_INCLUDE_NONE  // MuJoCo draws; this file makes no GL calls of its own
#include <GLFW/glfw3.h>
#include <link.h>

#include <s4c/controller/common.h>
#include <s4c/sim/image.h>
#include <s4c/sim/world.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

namespace s4c::viewer {
namespace {

std::string g_glfw_error;  // the last GLFW error, for the message of a failed call

void OnGlfwError(int code, const char* description) {
  g_glfw_error = std::string(description) + " (GLFW error " + std::to_string(code) + ")";
}

int FindLoaded(dl_phdr_info* info, size_t, void* found) {
  const char* name = info->dlpi_name;
  if (name == nullptr) return 0;
  const char* base = std::strrchr(name, '/');
  base = base ? base + 1 : name;
  for (const char* bad : {"libOSMesa.so", "libEGL.so"})
    if (std::strncmp(base, bad, std::strlen(bad)) == 0) {
      *static_cast<std::string*>(found) = name;
      return 1;
    }
  return 0;
}

const char* SlowName(double slow) {
  static char b[32];
  if (slow >= kFastest) return "x1 (real time)";
  std::snprintf(b, sizeof(b), "x1/%.0f (slow motion)", 1.0 / slow);
  return b;
}

}  // namespace

void CheckNoOffscreenGl() {
  std::string found;
  dl_iterate_phdr(FindLoaded, &found);
  if (!found.empty())
    throw Error("s4c-view: " + found +
                " is loaded into the viewer; MuJoCo would take its GL entry points instead of the window's "
                "(GLX). The viewer must link neither OSMesa nor EGL (viewer/CMakeLists.txt)");
}

// The keys and what they do: printed by ControlsText and drawn by `h` (mjr_overlay draws at
// most some 500 characters a column, so the actions are short).
constexpr std::pair<const char*, const char*> kControls[] = {
    {"space", "pause / resume"},
    {"right, .", "one 2 ms step (while paused)"},
    {"[  ]", "slow motion: halve / double (1/16x .. 1x)"},
    {"c, Tab", "next camera (shift+Tab: back)"},
    {"1 .. 9", "camera preset by number"},
    {"mouse", "free camera: left rotate, right move, wheel zoom"},
    {"shift+mouse", "the same in the horizontal plane"},
    {"p  f", "contact points / contact forces"},
    {"r", "restart the run"},
    {"h", "this help"},
    {"Esc, q", "quit"},
};

std::string ControlsText() {
  std::string text = "controls:\n";
  char b[128];
  for (const auto& [keys, action] : kControls) {
    std::snprintf(b, sizeof(b), "  %-13s %s\n", keys, action);
    text += b;
  }
  return text +
         "  (the camera presets are the scene's named cameras, then the free camera; dragging on a\n"
         "  fixed camera switches to the free one; a middle drag zooms too)\n";
}

LiveViewer::LiveViewer(const ViewerOptions& options)
    : options_(options), pacer_(options.slow), paused_(options.paused) {
  glfwSetErrorCallback(OnGlfwError);
  if (!glfwInit()) {
    const char* display = std::getenv("DISPLAY");
    throw Error("cannot open a window: " + g_glfw_error + " (DISPLAY is " +
                (display ? "'" + std::string(display) + "'" : std::string("not set")) +
                "); run it on a desktop, over `ssh -X`, or under `xvfb-run -a -s \"-screen 0 1280x720x24\"` for "
                "screenshots (docs/viewer.md)");
  }
  glfwWindowHint(GLFW_SAMPLES, 4);
  glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_NATIVE_CONTEXT_API);  // GLX, never EGL or OSMesa
  window_ = glfwCreateWindow(options_.width, options_.height, options_.title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    glfwTerminate();
    throw Error("cannot create a " + std::to_string(options_.width) + "x" +
                std::to_string(options_.height) + " OpenGL window: " + g_glfw_error);
  }
  glfwMakeContextCurrent(window_);
  // The viewer paces frames itself (frame_period_): a swap waiting for the display's vertical
  // blank would stall the simulation in between.
  glfwSwapInterval(0);
  if (const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor()); mode && mode->refreshRate > 0)
    frame_period_ = 1.0 / std::min(mode->refreshRate, 60);
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, OnKey);
  glfwSetCharCallback(window_, OnChar);
  glfwSetMouseButtonCallback(window_, OnButton);
  glfwSetCursorPosCallback(window_, OnCursor);
  glfwSetScrollCallback(window_, OnScroll);
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  preset_ = static_cast<int>(options_.cameras.size());
  for (std::size_t i = 0; i < options_.cameras.size(); ++i)
    if (options_.cameras[i] == options_.camera) preset_ = static_cast<int>(i);
  opened_ = Now();
}

LiveViewer::~LiveViewer() {
  if (attached_) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }
  glfwDestroyWindow(window_);
  glfwTerminate();
}

double LiveViewer::Now() const { return glfwGetTime(); }

void LiveViewer::BeginRun() {
  ending_ = Ending::kNone;
  finished_ = false;
  first_cycle_ = true;
  step_ = false;
}

void LiveViewer::Attach(const mjModel* model) {
  // A restart builds a new world: the GL context holds the old model's meshes and textures.
  if (attached_) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }
  // The free camera's pose survives a restart (a fixed camera ignores those fields).
  if (model_ == nullptr) mjv_defaultFreeCamera(model, &camera_);
  model_ = model;
  mjv_makeScene(model, &scene_, 2000);
  mjr_makeContext(model, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_WINDOW, &context_);
  attached_ = true;
  SelectCamera(preset_);
}

void LiveViewer::SelectCamera(int preset) {
  const int n = static_cast<int>(options_.cameras.size());
  preset_ = std::clamp(preset, 0, n);
  if (preset_ == n) {
    camera_.type = mjCAMERA_FREE;
  } else {
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = model_ ? mj_name2id(model_, mjOBJ_CAMERA, options_.cameras[preset_].c_str()) : 0;
  }
}

void LiveViewer::TogglePause() {
  paused_ = !paused_;
  meter_.Clear();
  if (!paused_) pacer_.Anchor(Now(), sim_t_);
}

void LiveViewer::ChangeSlow(double factor) {
  pacer_.SetSlow(pacer_.slow() * factor, Now(), sim_t_);
  meter_.Clear();
}

bool LiveViewer::ExitDue(double now) const {
  if (options_.exit_after < 0) return false;
  // Running: simulated seconds; paused or at the run's end, when simulated time stands still:
  // wall seconds since the window opened.
  if (finished_) return true;
  if (paused_) return now - opened_ >= options_.exit_after;
  return sim_t_ >= options_.exit_after - 1e-9;
}

bool LiveViewer::AfterCycle(const sim::World& world, const scenarios::CycleInfo& info) {
  if (world.model() != model_ || !attached_) Attach(world.model());
  period_ = world.control_period();
  sim_t_ = world.time();
  finished_ = info.cycle + 1 >= info.cycles;
  if (first_cycle_) {
    first_cycle_ = false;
    pacer_.Anchor(Now(), sim_t_);
    meter_.Clear();
    next_frame_ = 0;  // draw the first state at once
  }
  for (;;) {
    double now = Now();
    if (now >= next_frame_) {
      const double start = now;
      Frame(world, info, false);
      now = Now();
      // Drawing gets at most a third of the wall clock: where it is slow (software GL, a remote
      // display) the frame rate drops rather than the simulation's pace.
      draw_ = now - start;
      next_frame_ = now + std::max(frame_period_, 2.0 * draw_);
    }
    if (glfwWindowShouldClose(window_)) ending_ = Ending::kQuit;
    if (ending_ != Ending::kNone) return false;
    if (ExitDue(now)) {
      Frame(world, info, true);
      ending_ = Ending::kQuit;
      return false;
    }
    if (step_) {
      step_ = false;
      if (!finished_) return true;
    }
    if (paused_ || finished_) {
      glfwWaitEventsTimeout(std::max(0.0, next_frame_ - now));
      continue;
    }
    // The run may be up to a frame ahead of the wall clock (nobody sees it between frames): the
    // process then sleeps about once a frame rather than once a cycle, and a loaded machine,
    // slow to wake a sleeper, delays it less often.
    const double due = pacer_.Due(sim_t_) - frame_period_;
    if (now >= due) {
      // The run makes up for the time a frame took to draw; lagging further, it cannot keep up.
      pacer_.CatchUp(now, sim_t_, draw_);
      return true;
    }
    glfwWaitEventsTimeout(std::min(due, next_frame_) - now);
  }
}

void LiveViewer::Frame(const sim::World& world, const scenarios::CycleInfo& info, bool capture) {
  glfwPollEvents();
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  const mjrRect viewport{0, 0, w, h};
  mjv_updateScene(world.model(), const_cast<mjData*>(world.data()), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  AddHandMarker(info);
  mjr_render(viewport, &scene_, &context_);
  if (!paused_) meter_.Add(Now(), sim_t_);
  Overlay(info, viewport);
  if (capture && !options_.screenshot.empty()) {
    sim::Image image;
    image.width = w;
    image.height = h;
    std::vector<unsigned char> bottom_up(static_cast<std::size_t>(w) * h * 3);
    mjr_readPixels(bottom_up.data(), nullptr, viewport, &context_);
    image.rgb.resize(bottom_up.size());
    const std::size_t row = static_cast<std::size_t>(w) * 3;
    for (int r = 0; r < h; ++r)
      std::memcpy(image.rgb.data() + r * row, bottom_up.data() + static_cast<std::size_t>(h - 1 - r) * row, row);
    sim::WritePng(options_.screenshot, image);
    std::printf("s4c view: wrote %s (%dx%d, t = %.3f s)\n", options_.screenshot.c_str(), w, h, sim_t_);
  }
  glfwSwapBuffers(window_);
}

void LiveViewer::AddHandMarker(const scenarios::CycleInfo& info) {
  if (info.hand_target == nullptr) return;
  const sim::HandTarget& target = *info.hand_target;
  // A translucent sphere where the hand pulls the tool, and the target orientation's axes
  // (red x, green y, blue z), added after mjv_updateScene as the scene's own geoms are.
  mjtNum pos[3], mat[9];
  for (int r = 0; r < 3; ++r) {
    pos[r] = target.x(r);
    for (int c = 0; c < 3; ++c) mat[3 * r + c] = target.R(r, c);
  }
  const mjtNum size[3] = {0.03, 0.03, 0.03};  // [m]
  const float rgba[4] = {1.0f, 0.55f, 0.0f, 0.6f};
  if (scene_.ngeom >= scene_.maxgeom) return;
  mjvGeom* g = scene_.geoms + scene_.ngeom++;
  mjv_initGeom(g, mjGEOM_SPHERE, size, pos, mat, rgba);
  g->category = mjCAT_DECOR;
  std::snprintf(g->label, sizeof(g->label), "hand target");
  for (int axis = 0; axis < 3 && scene_.ngeom < scene_.maxgeom; ++axis) {
    const float color[4] = {axis == 0 ? 1.0f : 0.1f, axis == 1 ? 1.0f : 0.1f, axis == 2 ? 1.0f : 0.1f, 0.9f};
    mjvGeom* a = scene_.geoms + scene_.ngeom++;
    mjv_initGeom(a, mjGEOM_CAPSULE, size, pos, mat, color);
    a->category = mjCAT_DECOR;
    constexpr double kAxisLength = 0.08;  // [m]
    mjv_makeConnector(a, mjGEOM_CAPSULE, 0.004, pos[0], pos[1], pos[2], pos[0] + kAxisLength * target.R(0, axis),
                      pos[1] + kAxisLength * target.R(1, axis), pos[2] + kAxisLength * target.R(2, axis));
  }
}

void LiveViewer::Overlay(const scenarios::CycleInfo& info, const mjrRect& viewport) {
  std::string titles, values;
  char b[256];
  const auto line = [&](const char* title, const std::string& value) {
    titles += std::string(title) + "\n";
    values += value + "\n";
  };
  std::snprintf(b, sizeof(b), "%.3f s of %.3f s", sim_t_, static_cast<double>(info.cycles) * period_);
  line("time", b);
  const double factor = meter_.Factor();
  std::string speed = SlowName(pacer_.slow());
  if (factor >= 0 && !paused_ && !finished_) {
    std::snprintf(b, sizeof(b), ", measured x%.2f", factor);
    speed += b;
  }
  line("speed", speed);
  if (pacer_.Behind(Now()) && !paused_)
    line("", "this machine cannot keep up: slower than asked");
  line("controller", options_.controller);
  line("run", options_.run_name);
  if (info.phase) line("phase", info.phase);
  if (info.operator_torque) {
    std::string tau;
    for (int j = 0; j < info.operator_torque->size(); ++j) {
      std::snprintf(b, sizeof(b), "%s%+.2f", j ? " " : "", (*info.operator_torque)(j));
      tau += b;
    }
    line("operator", tau + " N m");
  }
  if (std::isfinite(info.weight_kg)) {
    std::snprintf(b, sizeof(b), "%.3f kg hung on", info.weight_kg);
    line("weight", b);
  }
  line("camera", preset_ < static_cast<int>(options_.cameras.size()) ? options_.cameras[preset_] : "free (mouse)");
  std::string state = finished_ ? "run ended: r restarts, q quits" : paused_ ? "PAUSED (space resumes, right arrow steps)" : "running";
  if (option_.flags[mjVIS_CONTACTPOINT]) state += ", contact points";
  if (option_.flags[mjVIS_CONTACTFORCE]) state += ", contact forces";
  line("state", state);
  if (!titles.empty()) titles.pop_back(), values.pop_back();
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, titles.c_str(), values.c_str(), &context_);
  if (show_help_) {
    std::string keys, actions;
    for (const auto& [k, a] : kControls) keys += std::string(k) + "\n", actions += std::string(a) + "\n";
    keys.pop_back(), actions.pop_back();
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, keys.c_str(), actions.c_str(), &context_);
  } else mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, "h: help", nullptr, &context_);
}

static LiveViewer* Self(GLFWwindow* w) { return static_cast<LiveViewer*>(glfwGetWindowUserPointer(w)); }

void LiveViewer::OnKey(GLFWwindow* w, int key, int, int action, int mods) {
  if (action == GLFW_RELEASE) return;
  LiveViewer* v = Self(w);
  const int n = static_cast<int>(v->options_.cameras.size()) + 1;
  switch (key) {
    case GLFW_KEY_ESCAPE: v->ending_ = Ending::kQuit; break;
    case GLFW_KEY_RIGHT: if (v->paused_) v->step_ = true; break;
    case GLFW_KEY_TAB: v->SelectCamera((v->preset_ + ((mods & GLFW_MOD_SHIFT) ? n - 1 : 1)) % n); break;
    default: break;
  }
}

void LiveViewer::OnChar(GLFWwindow* w, unsigned int c) {
  LiveViewer* v = Self(w);
  const int n = static_cast<int>(v->options_.cameras.size()) + 1;
  switch (c) {
    case ' ': v->TogglePause(); break;
    case '.': if (v->paused_) v->step_ = true; break;
    case '[': v->ChangeSlow(0.5); break;
    case ']': v->ChangeSlow(2.0); break;
    case 'c': v->SelectCamera((v->preset_ + 1) % n); break;
    case 'p': v->option_.flags[mjVIS_CONTACTPOINT] = !v->option_.flags[mjVIS_CONTACTPOINT]; break;
    case 'f': v->option_.flags[mjVIS_CONTACTFORCE] = !v->option_.flags[mjVIS_CONTACTFORCE]; break;
    case 'r': v->ending_ = Ending::kRestart; break;
    case 'q': v->ending_ = Ending::kQuit; break;
    case 'h':
      v->show_help_ = !v->show_help_;
      std::printf("%s", ControlsText().c_str());
      std::fflush(stdout);
      break;
    default:
      if (c >= '1' && c <= '9' && static_cast<int>(c - '1') < n) v->SelectCamera(static_cast<int>(c - '1'));
      break;
  }
}

void LiveViewer::OnButton(GLFWwindow* w, int button, int action, int) {
  LiveViewer* v = Self(w);
  const bool down = action == GLFW_PRESS;
  if (button == GLFW_MOUSE_BUTTON_LEFT) v->left_ = down;
  if (button == GLFW_MOUSE_BUTTON_RIGHT) v->right_ = down;
  if (button == GLFW_MOUSE_BUTTON_MIDDLE) v->middle_ = down;
  glfwGetCursorPos(w, &v->last_x_, &v->last_y_);
}

void LiveViewer::OnCursor(GLFWwindow* w, double x, double y) {
  LiveViewer* v = Self(w);
  const double dx = x - v->last_x_, dy = y - v->last_y_;
  v->last_x_ = x;
  v->last_y_ = y;
  if (!(v->left_ || v->right_ || v->middle_) || !v->attached_) return;
  // Dragging on a fixed camera switches to the free camera (where it was last left).
  if (v->camera_.type != mjCAMERA_FREE) v->SelectCamera(static_cast<int>(v->options_.cameras.size()));
  int width = 0, height = 0;
  glfwGetWindowSize(w, &width, &height);
  const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  int action = mjMOUSE_ZOOM;
  if (v->right_) action = shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V;
  else if (v->left_) action = shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V;
  mjv_moveCamera(v->model_, action, dx / std::max(height, 1), dy / std::max(height, 1), &v->scene_, &v->camera_);
}

void LiveViewer::OnScroll(GLFWwindow* w, double, double dy) {
  LiveViewer* v = Self(w);
  if (!v->attached_) return;
  if (v->camera_.type != mjCAMERA_FREE) v->SelectCamera(static_cast<int>(v->options_.cameras.size()));
  mjv_moveCamera(v->model_, mjMOUSE_ZOOM, 0, -0.05 * dy, &v->scene_, &v->camera_);
}

}  // namespace s4c::viewer
