#include "sim/door.h"

namespace s4c::sim {

void DoorConfig::Validate() const {
  if (!(release_angle > 0)) throw ConfigError("door: release_angle: expected > 0 rad");
  if (!(play > 0)) throw ConfigError("door: play: expected > 0 rad");
}

Door::Door(World& world, const DoorConfig& config) : world_(world), config_(config) {
  config_.Validate();
  mjModel* m = world_.mutable_model();
  for (auto [name, id, adr] : {std::tuple{&config_.hinge_joint, &hinge_, &hinge_qpos_},
                               std::tuple{&config_.handle_joint, &handle_, &handle_qpos_}}) {
    *id = mj_name2id(m, mjOBJ_JOINT, name->c_str());
    if (*id < 0 || m->jnt_type[*id] != mjJNT_HINGE)
      throw ConfigError(world_.config().mjcf_path + ": no hinge joint '" + *name + "' (the door needs it)");
    *adr = m->jnt_qposadr[*id];
  }
  if (!m->jnt_limited[hinge_])
    throw ConfigError(world_.config().mjcf_path + ": joint '" + config_.hinge_joint + "': the latch needs a range");
  open_limit_ = m->jnt_range[2 * hinge_ + 1];
  if (config_.release_angle >= m->jnt_range[2 * handle_ + 1])
    throw ConfigError(world_.config().mjcf_path + ": door release_angle " + std::to_string(config_.release_angle) +
                      " rad is beyond the handle's travel");
  Update();
}

double Door::angle() const noexcept { return world_.data()->qpos[hinge_qpos_]; }
double Door::handle_angle() const noexcept { return world_.data()->qpos[handle_qpos_]; }

void Door::Update() noexcept {
  const bool pressed = handle_angle() >= config_.release_angle;
  if (latched_ && pressed) latched_ = false;
  else if (!latched_ && !pressed && handle_angle() < 0.5 * config_.release_angle && angle() <= config_.play)
    latched_ = true;
  world_.mutable_model()->jnt_range[2 * hinge_ + 1] = latched_ ? config_.play : open_limit_;
}

}  // namespace s4c::sim
