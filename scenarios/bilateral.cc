#include <s4c/scenarios/bilateral.h>

#include <s4c/scenarios/config.h>

#include <filesystem>

namespace s4c::scenarios {

std::string DescribeFault(const Bilateral& system, double t) {
  const bool leader = system.leader().supervisor().faulted();
  const ArmSide& side = leader ? system.leader() : system.follower();
  return std::string(leader ? "leader" : "follower") + ": " + ToString(side.supervisor().fault()) + " at joint " +
         std::to_string(side.supervisor().fault_joint() + 1) + ", t = " + std::to_string(t) + " s";
}

SupervisorConfig DefaultSupervisor(const RobotModel& model) {
  SupervisorConfig s;
  s.torque_limit = model.effort_limits();
  s.lower = model.lower_limits();
  s.upper = model.upper_limits();
  s.velocity_limit.resize(model.dof());
  for (int k = 0; k < model.dof(); ++k) {
    const double v = model.joints()[k].velocity_limit;
    s.velocity_limit(k) = v > 0 ? 1.5 * v : 10.0;
    if (!(s.torque_limit(k) > 0)) s.torque_limit(k) = 1e3;
  }
  return s;
}

Bilateral::Bilateral(sim::World& world, BilateralConfig config) : world_(world) {
  const std::string dir = config.parameters_dir.empty() ? (std::filesystem::path(ModelsDir()) / "ident").string()
                                                        : config.parameters_dir;
  const char* names[2] = {"leader", "follower"};
  for (int i = 0; i < 2; ++i) {
    arms_[i] = &world.arm(names[i]);
    models_[i] = std::make_unique<RobotModel>(RobotModel::FromUrdfFile(arms_[i]->urdf_path(), arms_[i]->chain()));
    const ParameterFile file = LoadParameterFile(
        (std::filesystem::path(dir) / (std::string(names[i]) + config.parameters_suffix + ".yaml")).string(), *models_[i]);
    Regressor regressor(*models_[i], file.options);
    params_[i] = file.Parameters(regressor, config.estimate);
    if (config.viscous_only) params_[i].coulomb.setZero();
    ArmSideConfig side = i == 0 ? config.leader : config.follower;
    side.role = i == 0 ? Role::kLeader : Role::kFollower;
    side.architecture = config.architecture;
    if (side.supervisor.torque_limit.size() == 0) side.supervisor = DefaultSupervisor(*models_[i]);
    sides_[i] = std::make_unique<ArmSide>(*models_[i], params_[i], side, world.control_period());
    LinkConfig link = config.link;
    link.seed = config.link.seed * 2 + i;
    channels_[i] = std::make_unique<InProcessChannel>(link);
    states_[i] = ArmState::Zero(arms_[i]->dof());
    arms_[i]->Read(&states_[i]);
    sides_[i]->Reset(states_[i]);
    torques_[i].setZero(arms_[i]->dof());
  }
}

Status Bilateral::Cycle() noexcept {
  Status worst = Status::kOk;
  for (int i = 0; i < 2; ++i) {
    arms_[i]->Read(&states_[i]);
    // Side i hears the channel from the other side.
    const bool got = channels_[1 - i]->Receive(cycle_, &in_[i]);
    const Status s = sides_[i]->Update(states_[i], got ? &in_[i] : nullptr, &torques_[i], &out_[i]);
    if (s == Status::kFault)
      arms_[i]->Hold();
    else
      arms_[i]->Write(torques_[i]);
    if (s > worst) worst = s;
  }
  for (int i = 0; i < 2; ++i) channels_[i]->Send(out_[i], cycle_);
  ++cycle_;
  const Status w = world_.Step();
  return w > worst ? w : worst;
}

}  // namespace s4c::scenarios
