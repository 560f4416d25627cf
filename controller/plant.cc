#include <s4c/controller/plant.h>

#include <cmath>
#include <limits>

namespace s4c {

ArmPlant ArmPlant::Ideal(int dof) {
  ArmPlant p;
  for (JointVector* v : {&p.armature, &p.viscous, &p.coulomb, &p.stiction, &p.offset,
                         &p.encoder_resolution, &p.torque_resolution, &p.torque_limit,
                         &p.torque_noise})
    v->setZero(dof);
  p.hold_damping.setConstant(dof, 5.0);
  return p;
}

void ArmPlant::Validate(int dof, const std::string& where) const {
  auto check = [&](const JointVector& v, const char* field) {
    if (v.size() != dof)
      throw FieldError(&v, where + ": " + field,
                       "expected " + std::to_string(dof) + " values (one per controlled joint), found " +
                           std::to_string(v.size()));
    for (int i = 0; i < dof; ++i)
      if (!std::isfinite(v(i)) || v(i) < 0)
        throw FieldError(&v, where + ": " + field, "expected a finite value >= 0, found " + FormatNumber(v(i)), i);
  };
  check(armature, "armature");
  check(viscous, "viscous");
  check(coulomb, "coulomb");
  check(stiction, "stiction");
  check(encoder_resolution, "encoder_resolution");
  check(torque_resolution, "torque_resolution");
  check(torque_limit, "torque_limit");
  check(torque_noise, "torque_noise");
  check(hold_damping, "hold_damping");
  if (offset.size() != dof || !offset.allFinite())
    throw FieldError(&offset, where + ": offset", "expected " + std::to_string(dof) + " finite values");
  for (int i = 0; i < dof; ++i)
    if (stiction(i) < coulomb(i))
      throw FieldError(&stiction, where + ": stiction",
                       "expected >= coulomb (" + FormatNumber(coulomb(i)) + "), found " + FormatNumber(stiction(i)), i);
  if (!(stribeck_velocity > 0) || !std::isfinite(stribeck_velocity))
    throw FieldError(&stribeck_velocity, where + ": stribeck_velocity",
                     "expected > 0, found " + FormatNumber(stribeck_velocity));
  if (!(velocity_cutoff > 0) || !std::isfinite(velocity_cutoff))
    throw FieldError(&velocity_cutoff, where + ": velocity_cutoff",
                     "expected > 0 rad/s, found " + FormatNumber(velocity_cutoff));
}

JointVector DriveTorqueLimits(const ArmPlant& plant, const JointVector& effort) {
  JointVector limit = plant.torque_limit;
  for (int k = 0; k < limit.size(); ++k) {
    if (limit(k) <= 0 && k < effort.size()) limit(k) = effort(k);
    // An unlimited drive has no physical counterpart; RobotModel refuses a controlled joint
    // without a positive effort limit, so this is a caller passing no model limits.
    if (!(limit(k) > 0) || !std::isfinite(limit(k)))
      throw ConfigError("drive torque limit of joint " + std::to_string(k + 1) +
                        ": the plant's torque_limit is 0 (use the URDF's) and the model has no positive effort limit");
  }
  return limit;
}

Status DriveCommand(const ArmPlant& plant, const JointVector& limit, const JointVector& tau, JointVector* cmd) noexcept {
  if (tau.size() != limit.size()) return Status::kBadSize;
  if (!tau.allFinite()) return Status::kNotFinite;
  *cmd = tau;
  const Status s = Saturate(cmd, limit);
  for (int k = 0; k < cmd->size(); ++k) (*cmd)(k) = Quantize((*cmd)(k), plant.torque_resolution(k));
  return s;
}

}  // namespace s4c
