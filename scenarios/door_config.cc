// The door-study scenario file: loading and validation.

#include <s4c/scenarios/door_study.h>

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/archive.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/video_writer.h>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace s4c::scenarios {

namespace fs = std::filesystem;

void DoorStudyConfig::Validate() const {
  if (!(duration > 0) || !std::isfinite(duration))
    throw FieldError(&duration, "duration", "expected > 0 s, found " + FormatNumber(duration));
  settings.ValidateControllerSettings();
  door.Validate();
  if (!(open_angle > door.play) || !std::isfinite(open_angle))
    throw FieldError(&open_angle, "door.open_angle",
                     "expected more than the latch's play (" + FormatNumber(door.play) + " rad), found " +
                         FormatNumber(open_angle));
  if (!(contact_threshold > 0) || !std::isfinite(contact_threshold))
    throw FieldError(&contact_threshold, "door.contact_threshold", "expected > 0 N, found " + FormatNumber(contact_threshold));
  if (!(hand.stiffness > 0) || !std::isfinite(hand.stiffness))
    throw FieldError(&hand.stiffness, "operator.stiffness", "expected > 0 N/m, found " + FormatNumber(hand.stiffness));
  if (!(hand.damping >= 0) || !std::isfinite(hand.damping))
    throw FieldError(&hand.damping, "operator.damping", "expected >= 0 N s/m, found " + FormatNumber(hand.damping));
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
  for (auto [v, key] : {std::pair{&render.width, "render.width"}, std::pair{&render.height, "render.height"}})
    if (*v < 16 || *v % 2)
      throw FieldError(v, key, "expected an even size of at least 16 px, found " + std::to_string(*v));
  if (!(render.fps > 0) || render.fps > 100)
    throw FieldError(&render.fps, "render.fps", "expected 0 < fps <= 100, found " + FormatNumber(render.fps));
}

DoorStudyConfig LoadDoorStudy(const std::string& path) {
  yaml::Document doc = yaml::Document::Open(path, "scenario file", /*allow_base=*/true);
  DoorStudyConfig c;
  doc.Read(&c);
  c.file = path;
  c.settings.file = path;
  doc.Validate([&] { c.Validate(); });
  return c;
}

}  // namespace s4c::scenarios
