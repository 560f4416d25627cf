#include <s4c/sim/door.h>

#include <cmath>
#include <cstdio>

namespace s4c::sim {

void DoorConfig::Validate() const {
  if (!(release_angle > 0) || !std::isfinite(release_angle))
    throw FieldError(&release_angle, "door: release_angle", "expected > 0 rad, found " + FormatNumber(release_angle));
  if (!(play > 0) || !std::isfinite(play))
    throw FieldError(&play, "door: play", "expected > 0 rad, found " + FormatNumber(play));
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

std::string Door::Describe() const {
  const mjModel* m = world_.model();
  const int panel_body = m->jnt_bodyid[hinge_];
  int panel_geom = -1;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == panel_body && m->geom_type[g] == mjGEOM_BOX) panel_geom = g;
  auto spring_at_zero = [&](int j) { return m->jnt_stiffness[j] * (m->qpos_spring[m->jnt_qposadr[j]] - 0.0); };
  char b[640];
  std::snprintf(b, sizeof(b),
                "panel %.2f m x %.2f m x %.2f m, %.1f kg; closer %.1f N m at the closed stop rising by %.1f N m/rad, "
                "%.1f N m s/rad damping; lever handle: return spring %.2f N m at rest rising by %.2f N m/rad, travel "
                "%.2f rad; the latch releases at %.2f rad of handle travel and allows %.3f rad of play",
                panel_geom >= 0 ? 2 * m->geom_size[3 * panel_geom + 1] : 0.0,
                panel_geom >= 0 ? 2 * m->geom_size[3 * panel_geom + 2] : 0.0,
                panel_geom >= 0 ? 2 * m->geom_size[3 * panel_geom] : 0.0, m->body_mass[panel_body],
                -spring_at_zero(hinge_), m->jnt_stiffness[hinge_], m->dof_damping[m->jnt_dofadr[hinge_]],
                -spring_at_zero(handle_), m->jnt_stiffness[handle_], m->jnt_range[2 * handle_ + 1], config_.release_angle,
                config_.play);
  return b;
}

double Door::angle() const noexcept { return world_.data()->qpos[hinge_qpos_]; }
double Door::handle_angle() const noexcept { return world_.data()->qpos[handle_qpos_]; }

void Door::Update() noexcept {
  const double handle = handle_angle();
  if (latched_ && handle >= config_.release_angle) latched_ = false;
  else if (!latched_ && handle < 0.5 * config_.release_angle && angle() <= config_.play)
    latched_ = true;
  world_.mutable_model()->jnt_range[2 * hinge_ + 1] = latched_ ? config_.play : open_limit_;
}

}  // namespace s4c::sim
