#include <s4c/hw/deployment.h>

#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/model/robot_model.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/controller/teleop/registry.h>

#include <arpa/inet.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace s4c::hw {

void CheckAddress(const std::string& text, const void* field, const std::string& name) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) throw FieldError(field, name, "expected address:port, found '" + text + "'");
  const std::string host = text.substr(0, colon), port = text.substr(colon + 1);
  char* end = nullptr;
  errno = 0;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || errno != 0 || p < 0 || p > 65535)
    throw FieldError(field, name, "expected a port 0..65535 after ':', found '" + port + "' in '" + text + "'");
  in_addr a{};
  // The same spelling UdpLink accepts: a dotted IPv4 address or "localhost".
  if (inet_pton(AF_INET, (host == "localhost" ? std::string("127.0.0.1") : host).c_str(), &a) != 1)
    throw FieldError(field, name, "expected an IPv4 address before ':', found '" + host + "' in '" + text + "'");
}

int BarrettBackendConfig::BusPort() const noexcept {
  if (bus.size() < 4 || bus.compare(0, 3, "can") != 0 || bus.size() > 6) return -1;
  int port = 0;
  for (std::size_t i = 3; i < bus.size(); ++i) {
    if (bus[i] < '0' || bus[i] > '9') return -1;
    port = port * 10 + (bus[i] - '0');
  }
  return port;
}

void Deployment::Validate() const {
  if (role != "leader" && role != "follower")
    throw FieldError(&role, "role", "expected leader or follower, found '" + role + "'");
  if (!IsRegisteredController(controller.architecture)) {
    std::string names;
    for (const std::string& n : ControllerNames()) names += (names.empty() ? "" : ", ") + n;
    throw FieldError(&controller.architecture, "controller.architecture",
                     "expected one of " + names + "; found '" + controller.architecture + "'");
  }
  CheckAddress(link.local, &link.local, "link.local");
  CheckAddress(link.peer, &link.peer, "link.peer");
  if (!(link.restart_silence > 0) || !std::isfinite(link.restart_silence))
    throw FieldError(&link.restart_silence, "link.restart_silence",
                     "expected a finite value > 0 s, found " + FormatNumber(link.restart_silence));
  if (!(duration >= 0) || !std::isfinite(duration))
    throw FieldError(&duration, "duration", "expected a finite value >= 0 s (0: until a signal), found " + FormatNumber(duration));
  if (backend != "sim" && backend != "barrett")
    throw FieldError(&backend, "backend", "expected sim or barrett, found '" + backend + "'");
  if (sim.magnitude < 0) throw FieldError(&sim.magnitude, "sim.magnitude", "expected >= 0, found " + std::to_string(sim.magnitude));
  if (sim.trial < 0) throw FieldError(&sim.trial, "sim.trial", "expected >= 0, found " + std::to_string(sim.trial));
  if (!(sim.operator_delay >= 0)) throw FieldError(&sim.operator_delay, "sim.operator_delay", "expected >= 0 s, found " + FormatNumber(sim.operator_delay));
  if (role == "follower" && sim.operator_kind != SimOperator::kNone)
    throw FieldError(&sim.operator_kind, "sim.operator",
                     "the operator acts on the leader; a follower's surroundings are its scene (found a follower with an operator)");
  if (sim.operator_kind != SimOperator::kNone && sim.scenario.empty())
    throw FieldError(&sim.operator_kind, "sim.operator", "an operator needs sim.scenario (its torques, weights or hand plan)");
  if (barrett.BusPort() < 0)
    throw FieldError(&barrett.bus, "barrett.bus", "expected a SocketCAN interface can<N> (libbarrett's bus port N), found '" + barrett.bus + "'");
  if (barrett.dof != 0 && barrett.dof != 4 && barrett.dof != 7)
    throw FieldError(&barrett.dof, "barrett.dof", "expected 4 or 7 (0: leader 4, follower 7), found " + std::to_string(barrett.dof));
  const int wam_dof = barrett.ArmDof(leader());
  auto gains = [&](const JointVector& v, const char* name) {
    if (v.size() != 0 && v.size() != wam_dof)
      throw FieldError(&v, name, "expected " + std::to_string(wam_dof) + " values (one per joint of the " + std::to_string(wam_dof) +
                                     "-DOF WAM), found " + std::to_string(v.size()));
    for (int j = 0; j < v.size(); ++j)
      if (!(v(j) >= 0) || !std::isfinite(v(j)))
        throw FieldError(&v, name, "expected finite values >= 0, found " + FormatNumber(v(j)) + " at J" + std::to_string(j + 1));
  };
  gains(barrett.hold_kp, "barrett.hold_kp");
  gains(barrett.hold_kd, "barrett.hold_kd");
  if (backend == "barrett") {
    const bool request = controller.side.link_policy.relink == Relink::kRequest;
    if (request && barrett.link == BarrettLink::kAuto)
      throw FieldError(&barrett.link, "barrett.link",
                       "controller.link_policy.relink is request, so say when to ask: key or start (found auto)");
    if (!request && barrett.link != BarrettLink::kAuto)
      throw FieldError(&barrett.link, "barrett.link",
                       std::string("key and start ask to link, which needs controller.link_policy.relink: request (found ") +
                           (barrett.link == BarrettLink::kKey ? "key" : "start") + " with relink: auto)");
  }
  // The realtime block names its fields without the block's prefix; say where they are.
  try {
    realtime.Validate();
  } catch (const FieldError& e) {
    throw FieldError(e.field(), "realtime", e.problem());
  }
}

void Deployment::ValidateFor(int dof) const {
  controller.side.Validate(dof);
  auto size = [dof](const JointVector& v, const char* name) {
    if (v.size() != 0 && v.size() != dof)
      throw FieldError(&v, name, "expected " + std::to_string(dof) + " values (one per joint), found " + std::to_string(v.size()));
  };
  size(safety.torque_limit, "safety.torque_limit");
  size(safety.lower, "safety.lower");
  size(safety.upper, "safety.upper");
  size(safety.velocity_limit, "safety.velocity_limit");
  size(sim.start, "sim.start");
}

Deployment LoadDeployment(const std::string& path) {
  yaml::Document doc = yaml::Document::Open(path, "deployment file");
  Deployment d;
  doc.Read(&d);
  d.file = path;
  doc.Validate([&] { d.Validate(); });
  auto resolve = [&](std::string* p) {
    if (!p->empty()) *p = yaml::Resolve(path, *p);
  };
  resolve(&d.arm);
  resolve(&d.log);
  resolve(&d.sim.scene);
  resolve(&d.sim.scenario);
  resolve(&d.barrett.config);
  // The scenario is read only when the run starts (its operator, start pose and seed), after
  // the arms are set up: a wrong path must stop the deployment here, not then.
  doc.Validate([&] {
    if (!d.sim.scenario.empty() && !std::filesystem::is_regular_file(d.sim.scenario))
      throw FieldError(&d.sim.scenario, "sim.scenario", "no scenario file '" + d.sim.scenario + "'");
  });
  if (d.backend == "barrett" && !d.barrett.config.empty())
    doc.Validate([&] {
      if (!std::filesystem::is_regular_file(d.barrett.config))
        throw FieldError(&d.barrett.config, "barrett.config", "no libbarrett config file '" + d.barrett.config + "'");
    });
  if (d.parameters.empty())
    d.parameters = yaml::Resolve(d.arm, "../ident/" + d.role + "_coulomb.yaml");
  else
    resolve(&d.parameters);
  ArmFile arm;
  doc.Validate([&] {
    try {
      arm = LoadArmFile(d.arm);
    } catch (const ConfigError& e) {
      throw FieldError(&d.arm, "arm", e.what());
    }
  });
  const RobotModel model = RobotModel::FromUrdfFile(arm.urdf_path, arm.chain);
  doc.Validate([&] { d.ValidateFor(model.dof()); });
  return d;
}

}  // namespace s4c::hw
