#include <s4c/scenarios/hold_run.h>

#include <s4c/scenarios/memory.h>

#include <chrono>
#include <cmath>

namespace s4c::scenarios {

HoldLog::HoldLog(int dof, std::size_t capacity) {
  arm_ = ArmChannels::Add(&log_, "", dof);
  q_true_ = log_.AddJoints("q_true", "rad", dof, "true joint positions (the sim's; scoring only)");
  dq_true_ = log_.AddJoints("dq_true", "rad/s", dof, "true joint velocities");
  tau_applied_ = log_.AddJoints("tau_applied", "N m", dof, "torque the drives applied (saturated, quantized, noise)");
  tau_contact_ = log_.AddJoints("tau_contact_true", "N m", dof, "joint torques of all contact forces on the arm");
  sat_ = log_.AddJoints("sat", "1", dof, "1 where the supervisor clamped the joint's torque at its limit this cycle");
  flags_ = JointVector::Zero(dof);
  ReserveSpillingLog(&log_, capacity, "run: hold", 0.002 * static_cast<double>(capacity));
}

void HoldLog::Record(const RunLoop& loop, int i, const sim::SimArm& arm) noexcept {
  if (!log_.NewRow()) return;
  arm_.Record(&log_, loop, i);
  log_.Set(q_true_, arm.TrueQ());
  log_.Set(dq_true_, arm.TrueDq());
  log_.Set(tau_applied_, arm.AppliedTorque());
  log_.Set(tau_contact_, arm.TrueContactTorque());
  SaturationFlags(loop.arm(i).controller->saturated_joints(), static_cast<int>(flags_.size()), &flags_);
  log_.Set(sat_, flags_);
}

HoldControllers::HoldControllers(sim::World& world) : world_(world) {
  std::vector<LoopArm> arms;
  for (int i = 0; i < world.arm_count(); ++i) {
    sim::SimArm& arm = world.arm(i);
    models_.push_back(std::make_unique<RobotModel>(RobotModel::FromUrdfFile(arm.urdf_path(), arm.chain())));
    PidGains gains = PidGains::PaperTableII();
    if (gains.kp.size() != models_.back()->dof())
      throw ConfigError("hold run: arm '" + arm.name() + "' has " + std::to_string(models_.back()->dof()) +
                        " controlled joints; the Table II gains cover 4");
    ArmState s = ArmState::Zero(arm.dof());
    arm.Read(&s);
    // The arm sides' supervisor from the arm's own URDF limits: a home pose outside them, or a
    // hold that runs away, faults and is reported instead of being held regardless.
    controllers_.push_back(std::make_unique<JointHoldController>(*models_.back(), gains, s.q, world.control_period(),
                                                                 SupervisorConfig::FromModel(*models_.back())));
    arms.push_back({arm.name(), &arm, controllers_.back().get()});
  }
  clock_ = std::make_unique<sim::LockstepClock>(world);
  loop_ = std::make_unique<RunLoop>(std::move(arms), *clock_);
}

namespace {

// Records every arm after its controller ran, before the world steps.
struct RecordArms final : LoopHooks {
  sim::World& world;
  std::vector<HoldLog>* logs;
  RecordArms(sim::World& w, std::vector<HoldLog>* l) : world(w), logs(l) {}
  void AfterUpdate(const RunLoop& loop) override {
    for (int i = 0; i < loop.arm_count(); ++i) (*logs)[i].Record(loop, i, world.arm(i));
  }
};

}  // namespace

Status HoldControllers::Cycle(std::vector<HoldLog>* logs) noexcept {
  if (!logs) return loop_->Cycle();
  RecordArms hooks(world_, logs);
  return loop_->Cycle(&hooks);
}

HoldRunResult RunHold(sim::World& world, double duration, std::vector<HoldLog>* logs,
                      const std::function<void(double)>& progress) {
  HoldControllers controllers(world);
  std::vector<JointVector> q_ref;
  HoldRunResult result;
  // Saturated cycles per arm and joint, counted here rather than read back from the logs so an
  // unlogged run reports them too.
  std::vector<Eigen::VectorXd> saturated;
  for (int i = 0; i < world.arm_count(); ++i) {
    q_ref.push_back(world.arm(i).TrueQ());
    result.max_error.push_back(JointVector::Zero(world.arm(i).dof()));
    saturated.push_back(Eigen::VectorXd::Zero(world.arm(i).dof()));
  }
  const long cycles = std::lround(duration / world.control_period());
  const long per_second = std::lround(1.0 / world.control_period());
  const double t0 = world.time();
  const auto start = std::chrono::steady_clock::now();
  for (long c = 0; c < cycles; ++c) {
    controllers.Cycle(logs);
    if (logs)
      for (HoldLog& log : *logs) log.Spill();
    for (int i = 0; i < world.arm_count(); ++i) {
      result.max_error[i] = result.max_error[i].cwiseMax((world.arm(i).TrueQ() - q_ref[i]).cwiseAbs());
      const std::uint32_t mask = controllers.controller(i).saturated_joints();
      for (Eigen::Index j = 0; j < saturated[i].size(); ++j)
        if (mask & (1u << j)) saturated[i](j) += 1;
    }
    if (progress && (c + 1) % per_second == 0) progress(static_cast<double>(c + 1) / cycles);
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.simulated_seconds = world.time() - t0;
  result.faults = static_cast<int>(controllers.loop().faulted_cycles());
  result.first_fault = controllers.loop().DescribeFirstFault();
  result.warnings = world.warning_count();
  for (const Eigen::VectorXd& n : saturated) {
    SaturationTime s;
    s.seconds = n * world.control_period();
    s.fraction = cycles > 0 ? Eigen::VectorXd(n / static_cast<double>(cycles)) : Eigen::VectorXd(Eigen::VectorXd::Zero(n.size()));
    result.saturation.push_back(s);
  }
  return result;
}

}  // namespace s4c::scenarios
