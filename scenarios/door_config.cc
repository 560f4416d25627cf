// The door-study scenario file: loading and validation.

#include <s4c/scenarios/door_study.h>

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/archive.h>
#include <s4c/controller/limits.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/video_writer.h>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <tuple>

namespace s4c::scenarios {

namespace fs = std::filesystem;

void DoorStudyConfig::Validate() const {
  if (!(duration > 0 && duration <= limits::kMaxSimulatedSeconds))
    throw FieldError(&duration, "duration",
                     "expected > 0 and <= " + FormatNumber(limits::kMaxSimulatedSeconds) + " s (24 h), found " +
                         FormatNumber(duration));
  settings.ValidateControllerSettings();
  door.Validate();
  if (!(open_angle > door.play) || !std::isfinite(open_angle))
    throw FieldError(&open_angle, "door.open_angle",
                     "expected more than the latch's play (" + FormatNumber(door.play) + " rad), found " +
                         FormatNumber(open_angle));
  if (!(contact_threshold > 0) || !std::isfinite(contact_threshold))
    throw FieldError(&contact_threshold, "door.contact_threshold", "expected > 0 N, found " + FormatNumber(contact_threshold));
  hand.Validate("operator.");
  if (hand.waypoints.empty()) throw FieldError(&hand.waypoints, "operator.waypoints", "expected at least one");
  double plan = 0;
  for (size_t i = 0; i < hand.waypoints.size(); ++i) {
    const Waypoint& w = hand.waypoints[i];
    const std::string at = "operator.waypoints[" + std::to_string(i) + "]";
    if (!(w.time > 0) || !std::isfinite(w.time))
      throw FieldError(&w.time, at + ".time", "expected > 0 s (" + w.name + "), found " + FormatNumber(w.time));
    if (!(w.hold >= 0) || !std::isfinite(w.hold))
      throw FieldError(&w.hold, at + ".hold", "expected >= 0 s (" + w.name + "), found " + FormatNumber(w.hold));
    plan += w.time + w.hold;
  }
  if (plan > duration + 1e-9)
    throw FieldError(&hand.waypoints, "operator.waypoints",
                     "take " + FormatNumber(plan) + " s, longer than duration " + FormatNumber(duration) + " s");
  // The sweep's grid: each value one the operator may have (the hand's own limits), gains 0..1.
  struct Axis {
    const std::vector<double>* values;
    const char* key;
    double lo, hi;
    bool lo_open;
    const char* unit;
  };
  for (const Axis& x : {Axis{&sweep.stiffness, "sweep.stiffness", 0.0, INFINITY, true, "N/m"},
                        Axis{&sweep.damping, "sweep.damping", 0.0, INFINITY, false, "N s/m"},
                        Axis{&sweep.mass, "sweep.mass", 0.0, 10.0, false, "kg"},
                        Axis{&sweep.gains, "sweep.gains", 0.0, 1.0, false, ""}}) {
    if (x.values->empty()) throw FieldError(x.values, x.key, "expected at least one value");
    if (x.values->size() > static_cast<size_t>(limits::kMaxSweepValues))
      throw FieldError(x.values, x.key,
                       "expected at most " + std::to_string(limits::kMaxSweepValues) + " values, found " +
                           std::to_string(x.values->size()));
    for (size_t i = 0; i < x.values->size(); ++i) {
      const double v = (*x.values)[i];
      if (!std::isfinite(v) || (x.lo_open ? !(v > x.lo) : !(v >= x.lo)) || v > x.hi)
        throw FieldError(x.values, x.key,
                         std::string("expected ") + (x.lo_open ? "> " : ">= ") + FormatNumber(x.lo) +
                             (std::isfinite(x.hi) ? " and <= " + FormatNumber(x.hi) : std::string()) +
                             (*x.unit ? std::string(" ") + x.unit : std::string()) + ", found " + FormatNumber(v),
                         static_cast<int>(i));
    }
  }
  const size_t grid = sweep.stiffness.size() * sweep.damping.size() * sweep.mass.size();
  if (grid > static_cast<size_t>(limits::kMaxSweepGridPoints))
    throw FieldError(&sweep.stiffness, "sweep",
                     "expected a grid of at most " + std::to_string(limits::kMaxSweepGridPoints) +
                         " operator hands (stiffness x damping x mass), found " + std::to_string(sweep.stiffness.size()) +
                         " x " + std::to_string(sweep.damping.size()) + " x " + std::to_string(sweep.mass.size()) + " = " +
                         std::to_string(grid));
  for (size_t i = 0; i < sweep.controllers.size(); ++i) {
    try {
      ParseArchitecture(sweep.controllers[i]);
    } catch (const ConfigError& e) {
      throw FieldError(&sweep.controllers, "sweep.controllers", e.what(), static_cast<int>(i));
    }
  }
  if (!(sweep.duration >= 0 && sweep.duration <= limits::kMaxSimulatedSeconds))
    throw FieldError(&sweep.duration, "sweep.duration",
                     "expected >= 0 (0: the study's) and <= " + FormatNumber(limits::kMaxSimulatedSeconds) +
                         " s (24 h), found " + FormatNumber(sweep.duration));
  for (auto [v, key, max] : {std::tuple{&render.width, "render.width", limits::kMaxRenderWidth},
                             std::tuple{&render.height, "render.height", limits::kMaxRenderHeight}})
    if (*v < 16 || *v > max || *v % 2)
      throw FieldError(v, key,
                       "expected an even size of 16 to " + std::to_string(max) + " px, found " + std::to_string(*v));
  if (!(render.fps > 0) || render.fps > 100)
    throw FieldError(&render.fps, "render.fps", "expected 0 < fps <= 100, found " + FormatNumber(render.fps));
  if (render.shadow_size != 0 && (render.shadow_size < 64 || render.shadow_size > 8192))
    throw FieldError(&render.shadow_size, "render.shadow_size",
                     "expected 0 (the scene's) or 64 to 8192 px, found " + std::to_string(render.shadow_size));
  for (const auto& [event, cameras] : render.key_frames.Events())
    for (size_t i = 0; i < cameras->size(); ++i)
      for (size_t k = 0; k < i; ++k)
        if ((*cameras)[k] == (*cameras)[i])
          throw FieldError(cameras, std::string("render.key_frames.") + event,
                           "camera '" + (*cameras)[i] + "' is listed twice (its key frame would be written twice)",
                           static_cast<int>(i));
}

std::vector<std::string> DoorRenderConfig::CamerasOf(const std::string& event) const {
  for (const auto& [name, cameras] : key_frames.Events())
    if (event == name && !cameras->empty()) return *cameras;
  std::vector<std::string> cameras{camera};
  for (const auto& c : also)
    if (c != camera) cameras.push_back(c);
  return cameras;
}

DoorStudyConfig LoadDoorStudy(const std::string& path) {
  yaml::Document doc = yaml::Document::Open(path, "scenario file", /*allow_base=*/true);
  DoorStudyConfig c;
  doc.Read(&c);
  c.file = path;
  c.settings.file = path;
  doc.Validate([&] { c.Validate(); });
  std::vector<SceneName> cameras{{c.render.camera, &c.render.camera, "render.camera"}};
  for (size_t i = 0; i < c.render.also.size(); ++i)
    cameras.push_back({c.render.also[i], &c.render.also, "render.also", static_cast<int>(i)});
  for (const auto& [event, list] : c.render.key_frames.Events())
    for (size_t i = 0; i < list->size(); ++i)
      cameras.push_back({(*list)[i], list, std::string("render.key_frames.") + event, static_cast<int>(i)});
  doc.Validate([&] { ValidateAgainstScene(c.settings, c.scene, {{c.hand.hand_link, &c.hand.hand_link, "operator.hand_link"}}, cameras); });
  return c;
}

}  // namespace s4c::scenarios
