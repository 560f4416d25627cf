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
    throw FieldError(&sim.operator_kind, "sim.operator", "an operator needs sim.scenario (its torques or weights)");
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
