#include <s4c/scenarios/bilateral.h>

#include <s4c/controller/ident/regressor.h>
#include <s4c/controller/teleop/registry.h>
#include <s4c/scenarios/config.h>

#include <filesystem>

namespace s4c::scenarios {

SupervisorConfig DefaultSupervisor(const RobotModel& model) { return SupervisorConfig::FromModel(model); }

Bilateral::Bilateral(sim::World& world, BilateralConfig config) : Bilateral(world, std::move(config), LoopArm{}) {}

Bilateral::Bilateral(sim::World& world, BilateralConfig config, LoopArm leader) {
  const std::string dir = config.parameters_dir.empty() ? (std::filesystem::path(ModelsDir()) / "ident").string()
                                                        : config.parameters_dir;
  const char* names[2] = {"leader", "follower"};
  const bool replaced = leader.backend || leader.controller;
  ArmBackend* arms[2] = {leader.backend, nullptr};
  for (int i = replaced ? 1 : 0; i < 2; ++i) {
    sim::SimArm& arm = world.arm(names[i]);
    arms[i] = &arm;
    models_[i] = std::make_unique<RobotModel>(RobotModel::FromUrdfFile(arm.urdf_path(), arm.chain()));
    const ParameterFile file = LoadParameterFile(
        (std::filesystem::path(dir) / (std::string(names[i]) + config.parameters_suffix + ".yaml")).string(), *models_[i]);
    Regressor regressor(*models_[i], file.options);
    params_[i] = file.Parameters(regressor, config.estimate);
    if (config.viscous_only) params_[i].coulomb.setZero();
    ArmSideConfig side = i == 0 ? config.leader : config.follower;
    side.role = i == 0 ? Role::kLeader : Role::kFollower;
    if (side.supervisor.torque_limit.size() == 0) side.supervisor = DefaultSupervisor(*models_[i]);
    sides_[i] = MakeController(config.controller, {side.role, *models_[i], params_[i], side, world.control_period()});
    side_[i] = sides_[i].get();
  }
  if (replaced) side_[0] = leader.controller;
  clock_ = std::make_unique<sim::LockstepClock>(world);
  link_ = std::make_unique<InProcessLink>(config.link);
  loop_ = std::make_unique<RunLoop>(
      std::vector<LoopArm>{{names[0], arms[0], side_[0]}, {names[1], arms[1], side_[1]}}, *clock_, link_.get());
}

}  // namespace s4c::scenarios
