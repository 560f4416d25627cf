#include <s4c/scenarios/hold_run.h>

#include <chrono>
#include <cmath>

namespace s4c::scenarios {

HoldControllers::HoldControllers(sim::World& world) : world_(world) {
  for (int i = 0; i < world.arm_count(); ++i) {
    sim::SimArm& arm = world.arm(i);
    models_.push_back(
        std::make_unique<RobotModel>(RobotModel::FromUrdfFile(arm.urdf_path(), arm.chain())));
    PidGains gains = PidGains::PaperTableII();
    if (gains.kp.size() != models_.back()->dof())
      throw ConfigError("hold run: arm '" + arm.name() + "' has " +
                        std::to_string(models_.back()->dof()) +
                        " controlled joints; the Table II gains cover 4");
    ArmState s = ArmState::Zero(arm.dof());
    arm.Read(&s);
    controllers_.push_back(
        std::make_unique<JointHoldController>(*models_.back(), gains, s.q, world.control_period()));
    states_.push_back(s);
    torques_.push_back(JointVector::Zero(arm.dof()));
  }
}

Status HoldControllers::Cycle(std::vector<sim::ArmRecorder>* recorders) noexcept {
  Status worst = Status::kOk;
  for (int i = 0; i < world_.arm_count(); ++i) {
    sim::SimArm& arm = world_.arm(i);
    arm.Read(&states_[i]);
    const Status s = controllers_[i]->Update(states_[i], &torques_[i]);
    if (s == Status::kOk || s == Status::kLimit)
      arm.Write(torques_[i]);
    else
      arm.Hold();
    if (s > worst) worst = s;
    if (recorders) (*recorders)[i].Record(states_[i], torques_[i], arm, s);
  }
  const Status w = world_.Step();
  return w > worst ? w : worst;
}

HoldRunResult RunHold(sim::World& world, double duration, std::vector<sim::ArmRecorder>* recorders,
                      const std::function<void(double)>& progress) {
  HoldControllers controllers(world);
  std::vector<JointVector> q_ref;
  HoldRunResult result;
  for (int i = 0; i < world.arm_count(); ++i) {
    q_ref.push_back(world.arm(i).TrueQ());
    result.max_error.push_back(JointVector::Zero(world.arm(i).dof()));
  }
  const long cycles = std::lround(duration / world.control_period());
  const long per_second = std::lround(1.0 / world.control_period());
  const double t0 = world.time();
  const auto start = std::chrono::steady_clock::now();
  for (long c = 0; c < cycles; ++c) {
    if (controllers.Cycle(recorders) == Status::kFault) ++result.faults;
    for (int i = 0; i < world.arm_count(); ++i)
      result.max_error[i] =
          result.max_error[i].cwiseMax((world.arm(i).TrueQ() - q_ref[i]).cwiseAbs());
    if (progress && (c + 1) % per_second == 0) progress(static_cast<double>(c + 1) / cycles);
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.simulated_seconds = world.time() - t0;
  result.warnings = world.warning_count();
  return result;
}

}  // namespace s4c::scenarios
