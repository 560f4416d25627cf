#pragma once
// The live viewer's window (GLFW, GLX) and the observer that runs a scenario in it: after each
// 2 ms cycle of RunTrial or RunDoorTrial it holds the run to the wall clock (at a slow-motion
// factor), handles the window's input, blocks while paused, and draws the scene at the display
// rate. docs/viewer.md describes the controls.
//
// GL: GLFW loads libGL (GLX) when it creates the window's context; MuJoCo's mjr_makeContext then
// finds GL's entry points in the libraries loaded into the process. libOSMesa must not be loaded
// beside it (both export the same GL entry points): this program does not link the OSMesa
// renderer (no_offscreen_renderer.cc), and CheckNoOffscreenGl refuses to start if it is loaded.

#include <s4c/scenarios/cycle_observer.h>
#include <s4c/viewer/pacer.h>

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

struct GLFWwindow;

namespace s4c::viewer {

/// Throws s4c::Error if libOSMesa or libEGL is loaded into this process (see the top of this file).
void CheckNoOffscreenGl();

/// The controls, one per line, as `--help`, the start of a session and `h` print them.
std::string ControlsText();

struct ViewerOptions {
  std::string title = "s4c view";
  /// The model's named cameras, in model order; the presets are these and then "free".
  std::vector<std::string> cameras;
  std::string camera;            ///< the camera at the start: one of `cameras` or "free"
  double slow = 1.0;             ///< slow-motion factor, kSlowest..kFastest
  bool paused = false;           ///< start paused
  std::string screenshot;        ///< PNG of the window, written when exit_after is reached
  double exit_after = -1;        ///< < 0: run until quit (see docs/viewer.md for the rule)
  std::string controller;        ///< for the overlay
  std::string run_name;          ///< for the overlay, e.g. "free motion, magnitude 0, trial 0"
  int width = 1280, height = 720;  ///< window size [px]
};

/// Why a run handed back control.
enum class Ending { kNone, kQuit, kRestart };

/// One window for a session of runs (restarts make new worlds; the window stays).
class LiveViewer final : public scenarios::CycleObserver {
 public:
  /// Opens the window. Throws s4c::Error naming the reason (no display, no GLX) if it cannot.
  explicit LiveViewer(const ViewerOptions& options);
  ~LiveViewer() override;
  LiveViewer(const LiveViewer&) = delete;
  LiveViewer& operator=(const LiveViewer&) = delete;

  /// Before each run: clears the previous run's ending and schedule.
  void BeginRun();
  bool AfterCycle(const sim::World& world, const scenarios::CycleInfo& info) override;
  Ending ending() const { return ending_; }

 private:
  static void OnKey(GLFWwindow* w, int key, int scancode, int action, int mods);
  static void OnChar(GLFWwindow* w, unsigned int codepoint);
  static void OnButton(GLFWwindow* w, int button, int action, int mods);
  static void OnCursor(GLFWwindow* w, double x, double y);
  static void OnScroll(GLFWwindow* w, double dx, double dy);

  void Attach(const mjModel* model);
  void Frame(const sim::World& world, const scenarios::CycleInfo& info, bool capture);
  void Overlay(const scenarios::CycleInfo& info, const mjrRect& viewport);
  void AddHandMarker(const scenarios::CycleInfo& info);
  void SelectCamera(int preset);
  void TogglePause();
  void ChangeSlow(double factor);
  bool ExitDue(double now) const;
  double Now() const;

  ViewerOptions options_;
  GLFWwindow* window_ = nullptr;
  const mjModel* model_ = nullptr;  // the model the GL context was made for
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  bool attached_ = false;
  int preset_ = 0;  // index into options_.cameras; == cameras.size(): the free camera

  Pacer pacer_;
  RateMeter meter_;
  double frame_period_ = 1.0 / 60.0;
  double next_frame_ = 0;
  double draw_ = 0;            // how long the last frame took to draw [s]
  double opened_ = 0;          // wall time the window opened
  double sim_t_ = 0;           // simulated time at the end of the last cycle
  double period_ = 0.002;
  bool paused_ = false, step_ = false, finished_ = false, show_help_ = false, first_cycle_ = true;
  Ending ending_ = Ending::kNone;

  // Mouse state for the free camera.
  bool left_ = false, right_ = false, middle_ = false;
  double last_x_ = 0, last_y_ = 0;
};

}  // namespace s4c::viewer
