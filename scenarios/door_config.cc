// The door-study scenario file: loading and validation.

#include <s4c/scenarios/door_study.h>

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/video_writer.h>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace s4c::scenarios {

using namespace yaml;
namespace fs = std::filesystem;

void DoorStudyConfig::Validate() const {
  const std::string f = file.empty() ? "door study" : file;
  if (!(duration > 0)) throw ConfigError(f + ": duration: expected > 0 s");
  if (settings.start.size() != 4) throw ConfigError(f + ": start: expected 4 joint positions");
  settings.ValidateControllerSettings(f);
  try {
    door.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(f + ": " + e.what());
  }
  if (!(open_angle > door.play)) throw ConfigError(f + ": door.open_angle: expected more than the latch's play");
  if (!(contact_threshold > 0)) throw ConfigError(f + ": door.contact_threshold: expected > 0 N");
  if (!(hand.stiffness > 0)) throw ConfigError(f + ": operator.stiffness: expected > 0 N/m");
  if (!(hand.damping >= 0)) throw ConfigError(f + ": operator.damping: expected >= 0 N s/m");
  if (hand.waypoints.empty()) throw ConfigError(f + ": operator.waypoints: expected at least one");
  double plan = 0;
  for (size_t i = 0; i < hand.waypoints.size(); ++i) {
    const Waypoint& w = hand.waypoints[i];
    const std::string at = f + ": operator.waypoints[" + std::to_string(i) + "] (" + w.name + ")";
    if (!(w.time > 0)) throw ConfigError(at + ": time: expected > 0 s");
    if (!(w.hold >= 0)) throw ConfigError(at + ": hold: expected >= 0 s");
    plan += w.time + w.hold;
  }
  if (plan > duration + 1e-9)
    throw ConfigError(f + ": operator.waypoints take " + std::to_string(plan) + " s, longer than duration " +
                      std::to_string(duration) + " s");
  if (render.width < 16 || render.height < 16 || render.width % 2 || render.height % 2)
    throw ConfigError(f + ": render: width and height: expected even sizes of at least 16 px");
  if (!(render.fps > 0) || render.fps > 100) throw ConfigError(f + ": render.fps: expected 0 < fps <= 100");
}

DoorStudyConfig LoadDoorStudy(const std::string& path) {
  const YAML::Node root = yaml::LoadFile(path, "scenario file");
  DoorStudyConfig c;
  c.file = path;
  c.settings.file = path;
  auto from = [&](const char*) -> const std::string& { return path; };
  c.name = String(Required(root, "name", path), path, "name");
  if (root["scene"]) c.scene = String(root["scene"], path, "scene");
  c.duration = Double(Required(root, "duration", path), path, "duration");
  c.settings.start = Vector(Required(root, "start", path), path, "start", 4);
  ReadControllerFields(root, from, &c.settings);
  if (const YAML::Node d = root["door"]) {
    if (d["release_angle"]) c.door.release_angle = Double(d["release_angle"], path, "door.release_angle");
    if (d["play"]) c.door.play = Double(d["play"], path, "door.play");
    if (d["open_angle"]) c.open_angle = Double(d["open_angle"], path, "door.open_angle");
    if (d["contact_threshold"]) c.contact_threshold = Double(d["contact_threshold"], path, "door.contact_threshold");
  }
  const YAML::Node op = Required(root, "operator", path);
  if (op["stiffness"]) c.hand.stiffness = Double(op["stiffness"], path, "operator.stiffness");
  if (op["damping"]) c.hand.damping = Double(op["damping"], path, "operator.damping");
  if (op["hand_link"]) c.hand.hand_link = String(op["hand_link"], path, "operator.hand_link");
  if (op["tool_link"]) c.hand.tool_link = String(op["tool_link"], path, "operator.tool_link");
  const YAML::Node wps = Required(op, "waypoints", path, "operator.");
  if (!wps.IsSequence()) throw ConfigError(Where(path, wps, "operator.waypoints") + ": expected a list");
  for (size_t i = 0; i < wps.size(); ++i) {
    const std::string at = "operator.waypoints[" + std::to_string(i) + "].";
    Waypoint w;
    w.name = String(Required(wps[i], "name", path, at), path, at + "name");
    w.position = Vector(Required(wps[i], "position", path, at), path, at + "position", 3).head<3>();
    w.time = Double(Required(wps[i], "time", path, at), path, at + "time");
    if (wps[i]["hold"]) w.hold = Double(wps[i]["hold"], path, at + "hold");
    c.hand.waypoints.push_back(w);
  }
  if (const YAML::Node r = root["render"]) {
    if (r["camera"]) c.render.camera = String(r["camera"], path, "render.camera");
    if (const YAML::Node a = r["also"]) {
      if (!a.IsSequence()) throw ConfigError(Where(path, a, "render.also") + ": expected a list of camera names");
      for (size_t i = 0; i < a.size(); ++i) c.render.also.push_back(String(a[i], path, "render.also[" + std::to_string(i) + "]"));
    }
    if (r["width"]) c.render.width = static_cast<int>(Double(r["width"], path, "render.width"));
    if (r["height"]) c.render.height = static_cast<int>(Double(r["height"], path, "render.height"));
    if (r["fps"]) c.render.fps = Double(r["fps"], path, "render.fps");
  }
  c.Validate();
  return c;
}

}  // namespace s4c::scenarios
