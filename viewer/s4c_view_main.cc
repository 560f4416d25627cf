// s4c-view: a scenario file run live in a window, through the same runners as the headless
// commands (RunTrial for free motion and hard contact, RunDoorTrial for the door study) with
// the viewer as their cycle observer. `s4c view ...` runs this program (it sits next to s4c).

#include <s4c/controller/common.h>
#include <s4c/controller/teleop/registry.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/data_paths.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/format.h>
#include <s4c/sim/world.h>
#include <s4c/viewer/live_viewer.h>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace s4c::viewer {
namespace {

namespace fs = std::filesystem;

struct Args {
  std::string file;
  std::string controller, camera, screenshot;
  std::optional<int> magnitude, trial;
  std::optional<double> duration;
  std::string slow = "1";
  std::optional<double> exit_after;
  bool paused = false;
};

// A free-motion or hard-contact file states `kind:` (itself or through its `base:` chain); a
// door file has none.
bool IsExperimentFile(const std::string& path) {
  std::string file = path;
  for (int depth = 0; depth < 16; ++depth) {
    YAML::Node node;
    try {
      node = YAML::LoadFile(file);
    } catch (const YAML::Exception&) {
      return true;  // LoadExperiment reports the file's syntax error with its line
    }
    if (!node.IsMap()) return true;
    if (node["kind"]) return true;
    if (node["operator"] || node["door"]) return false;
    if (!node["base"]) return true;
    file = (fs::path(file).parent_path() / node["base"].as<std::string>()).string();
  }
  return true;
}

std::vector<std::string> CameraNames(const sim::SceneConfig& scene) {
  sim::World world(scene);
  std::vector<std::string> names;
  for (int i = 0; i < world.model()->ncam; ++i) names.emplace_back(mj_id2name(world.model(), mjOBJ_CAMERA, i));
  return names;
}

std::string Join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

std::string ResolveController(const std::string& given, const std::vector<std::string>& file_controllers,
                              const std::string& file) {
  if (given.empty()) {
    if (file_controllers.empty()) throw ConfigError(file + ": controllers: the file lists none; give --controller");
    return file_controllers.front();
  }
  if (!IsRegisteredController(given))
    throw ConfigError("--controller: unknown controller '" + given + "' (expected one of " + Join(ControllerNames()) + ")");
  return given;
}

std::string ResolveCamera(const std::string& given, const std::string& file_camera, const std::vector<std::string>& cameras) {
  const std::string camera = given.empty() ? file_camera : given;
  if (camera == "free") return camera;
  for (const auto& c : cameras)
    if (c == camera) return camera;
  throw ConfigError(std::string(given.empty() ? "the scenario's camera" : "--camera") + ": the scene has no camera '" +
                    camera + "' (expected one of " + Join(cameras) + ", or free)");
}

// "0.25" or "1/4".
double ParseSlow(const std::string& text) {
  const auto number = [&](const std::string& part) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size())
      throw ConfigError("--slow: expected a number or a fraction such as 1/4, found '" + text + "'");
    return v;
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) return number(text);
  return number(text.substr(0, slash)) / number(text.substr(slash + 1));
}

void CheckRange(const std::optional<int>& value, int count, const char* flag, const std::string& what) {
  if (value && (*value < 0 || *value >= count))
    throw ConfigError(std::string(flag) + ": expected 0.." + std::to_string(count - 1) + " (" + what + "), found " +
                      std::to_string(*value));
}

bool Restarting(const LiveViewer& viewer) {
  if (viewer.ending() != Ending::kRestart) return false;
  std::printf("s4c view: restart\n");
  std::fflush(stdout);
  return true;
}

// MuJoCo's own handler of a fatal error (mju_error: e.g. a window's GL context that lacks what
// mjr_makeContext needs) prints the error and waits for Enter; the viewer says what failed and
// exits instead.
void OnMujocoError(const char* message) {
  std::fprintf(stderr, "s4c view: error: MuJoCo: %s\n", message);
  std::exit(2);
}

int Run(const Args& a) {
  CheckNoOffscreenGl();
  mju_user_error = OnMujocoError;
  const double slow = ParseSlow(a.slow);
  if (!(slow >= kSlowest && slow <= kFastest))
    throw ConfigError("--slow: expected 1/16 <= F <= 1 (real time is the fastest), found " + a.slow);
  if (a.exit_after && !(*a.exit_after >= 0))
    throw ConfigError("--exit-after: expected S >= 0 s, found " + scenarios::Num(*a.exit_after));
  if (!a.screenshot.empty() && !a.exit_after)
    throw ConfigError("--screenshot: needs --exit-after S (when to take it)");
  if (a.duration && !(*a.duration > 0)) throw ConfigError("--duration: expected > 0 s, found " + scenarios::Num(*a.duration));
  const std::string path = scenarios::ModelPath(a.file);
  ViewerOptions o;
  o.slow = slow;
  o.paused = a.paused;
  o.screenshot = a.screenshot;
  o.exit_after = a.exit_after.value_or(-1);
  o.title = "s4c view: " + a.file;

  if (IsExperimentFile(path)) {
    scenarios::ExperimentConfig c = scenarios::LoadExperiment(path);
    CheckRange(a.magnitude, c.magnitudes(), "--magnitude",
               c.kind == scenarios::ExperimentKind::kFreeMotion ? "a row of free_motion.amplitudes" : "an entry of hard_contact.weights");
    CheckRange(a.trial, c.trials, "--trial", "the file's trials");
    if (a.duration) c.duration = *a.duration;
    const std::string controller = ResolveController(a.controller, c.controllers, c.file);
    sim::SceneConfig scene = scenarios::LoadScene(scenarios::ModelPath(c.scene));
    o.cameras = CameraNames(scene);
    o.camera = ResolveCamera(a.camera, c.camera, o.cameras);
    o.controller = controller;
    const int m = a.magnitude.value_or(0), t = a.trial.value_or(0);
    const bool free = c.kind == scenarios::ExperimentKind::kFreeMotion;
    o.run_name = std::string(free ? "free motion" : "hard contact") + " (" + c.name + "), magnitude " + std::to_string(m) +
                 ", trial " + std::to_string(t);
    std::printf("s4c view: %s, %s, %.1f s\n%s", o.run_name.c_str(), controller.c_str(), c.duration, ControlsText().c_str());
    std::fflush(stdout);
    LiveViewer viewer(o);
    do {
      viewer.BeginRun();
      scenarios::RunTrial(c, controller, m, t, "", &viewer);
    } while (Restarting(viewer));
    return 0;
  }

  if (a.magnitude || a.trial)
    throw ConfigError(std::string(a.magnitude ? "--magnitude" : "--trial") +
                      ": applies to free-motion and hard-contact files; " + a.file + " is a door study");
  scenarios::DoorStudyConfig c = scenarios::LoadDoorStudy(path);
  if (a.duration) c.duration = *a.duration;
  const std::string controller = ResolveController(a.controller, c.settings.controllers, c.file);
  o.cameras = CameraNames(scenarios::DoorScene(c, c.settings.seed));
  o.camera = ResolveCamera(a.camera, c.render.camera, o.cameras);
  o.controller = controller;
  o.run_name = "door study (" + c.name + ")";
  std::printf("s4c view: %s, %s, %.1f s\n%s", o.run_name.c_str(), controller.c_str(), c.duration, ControlsText().c_str());
  std::fflush(stdout);
  LiveViewer viewer(o);
  do {
    viewer.BeginRun();
    scenarios::RunDoorTrial(c, controller, {}, {}, false, &viewer);
  } while (Restarting(viewer));
  return 0;
}

}  // namespace
}  // namespace s4c::viewer

int main(int argc, char** argv) {
  using namespace s4c::viewer;
  CLI::App app{"s4c view: run a scenario live in a window, with the controllers and runners of the headless "
               "commands (free motion and hard contact as `s4c evaluate` runs one trial, the door as `s4c door` "
               "runs one controller)"};
  app.name("s4c view");
  Args a;
  app.add_option("scenario", a.file, "scenario file: scenarios/free_motion.yaml, hard_contact.yaml, door.yaml, ...")
      ->required();
  app.add_option("--controller", a.controller, "controller to run (default: the file's first)");
  app.add_option("--magnitude", a.magnitude, "free motion / hard contact: magnitude index, from 0 (default 0)");
  app.add_option("--trial", a.trial, "free motion / hard contact: trial index, from 0 (default 0)");
  app.add_option("--duration", a.duration, "simulated seconds (default: the file's duration)");
  app.add_option("--camera", a.camera, "a camera of the scene, or free (default: the file's camera)");
  app.add_option("--slow", a.slow, "slow-motion factor, 1/16 .. 1, as 0.25 or 1/4 (1: real time)")->capture_default_str();
  app.add_flag("--paused", a.paused, "start paused (space resumes)");
  app.add_option("--screenshot", a.screenshot, "write a PNG of the window when --exit-after is reached, and exit");
  app.add_option("--exit-after", a.exit_after,
                 "exit after S simulated seconds (wall seconds while paused; at once when the run ends)");
  app.footer(ControlsText() + "\nThe viewer needs a display: a desktop, `ssh -X`, or xvfb-run (docs/viewer.md).\n" +
             s4c::scenarios::DataLookupNote());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return Run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "s4c view: error: %s\n", e.what());
    return 2;
  }
}
