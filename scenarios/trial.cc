// One transparency trial in the lockstep sim: the operator torque or the hung weight, the log.

#include <s4c/scenarios/experiments.h>

#include <s4c/controller/model/dynamics.h>
#include <s4c/controller/teleop/passivity.h>

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/group_log.h>
#include <s4c/scenarios/memory.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/offscreen_renderer.h>

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

namespace s4c::scenarios {

namespace {

constexpr double kGravity = 9.81;
constexpr double kScaleResolution = 1e-4 * kGravity;  // 0.1 g in newtons

}  // namespace

std::uint64_t TrialSeed(const ExperimentConfig& config, int magnitude, int trial) noexcept {
  return config.seed * 1000u + static_cast<unsigned>(magnitude) * 10u + static_cast<unsigned>(trial);
}

void OperatorTorque(const ExperimentConfig& config, int magnitude, int trial, double t, JointVector* tau) noexcept {
  for (int j = 0; j < tau->size(); ++j) {
    const double phase = config.phase_per_trial * trial + config.phase_per_joint * j;
    (*tau)(j) = config.amplitudes[magnitude](j) * std::sin(2 * M_PI * config.frequencies(j) * t + phase);
  }
}

double WeightLoaded(const ExperimentConfig& config, double t) noexcept {
  return config.load_time > 0 ? std::min(1.0, t / config.load_time) : 1.0;
}

void AddTrialWeight(const ExperimentConfig& config, int magnitude, sim::ArmSetup* leader) {
  sim::Payload p;
  p.name = "weight";
  p.link = config.weight_link;
  p.pos = config.weight_offset;
  p.mass = config.WeightKg(magnitude);
  leader->payloads.push_back(p);
}

void AddPassivityChannels(Log* log, int joints) {
  for (const char* side : {"l", "f"}) {
    const std::string who = side[0] == 'l' ? "leader" : "follower";
    log->AddJoints(std::string("ein_") + side, "J", joints, "energy the " + who + " has put into the channel (E_in)");
    log->AddJoints(std::string("eout_") + side, "J", joints, "energy the channel has given out at the " + who + " (E_out)");
    log->AddJoints(std::string("w_") + side, "J", joints,
                   "the " + who + "'s observed channel energy W = E_in of the other side as received - E_out");
    log->AddJoints(std::string("pcd_") + side, "J", joints, "energy the passivity controller has dissipated at the " + who);
  }
}

PassivityRecorder::PassivityRecorder(const Log& log)
    : at_{log.Index("ein_l"), log.Index("eout_l"), log.Index("w_l"), log.Index("pcd_l"),
          log.Index("ein_f"), log.Index("eout_f"), log.Index("w_f"), log.Index("pcd_f")} {}

void PassivityRecorder::Record(const Bilateral& system, Log* log) const noexcept {
  for (int side = 0; side < 2; ++side) {
    const PassivityObserver* o = system.side(side).passivity();
    if (!o) continue;
    const int* at = &at_[4 * static_cast<std::size_t>(side)];
    log->Set(at[0], o->energy_in());
    log->Set(at[1], o->energy_out());
    log->Set(at[2], o->observed());
    log->Set(at[3], o->dissipated());
  }
}

Log MakeTrialLog(int n, std::size_t rows, const std::string& run, double duration) {
  Log log;
  log.AddScalar("t", "s", "time at the start of the cycle");
  log.AddJoints("q_l", "rad", n, "leader joint positions (true)");
  log.AddJoints("q_f", "rad", n, "follower joint positions (true)");
  log.AddJoints("dq_l", "rad/s", n, "leader joint velocities (true)");
  log.AddJoints("dq_f", "rad/s", n, "follower joint velocities (true)");
  log.AddJoints("tau_h_hat", "N m", n, "operator torque as the leader estimates it (minus its external-torque estimate)");
  log.AddJoints("tau_e_hat", "N m", n, "environment torque as the follower estimates it");
  log.AddJoints("tau_h_true", "N m", n, "operator torque (free motion: the applied torque; hard contact: J^T of the weight)");
  log.AddJoints("tau_e_true", "N m", n, "environment torque (minus the contact torques on the follower)");
  log.AddScalar("scale", "N", "kitchen-scale reading, 0.1 g resolution (hard contact; 0 otherwise)");
  log.AddJoints("sat_l", "1", n, "1 where the leader's supervisor clamped the joint's torque at its limit this cycle");
  log.AddJoints("sat_f", "1", n, "1 where the follower's supervisor clamped the joint's torque at its limit this cycle");
  AddPassivityChannels(&log, n);
  ReserveLog(&log, rows, run, duration < 0 ? 0.002 * static_cast<double>(rows) : duration);
  return log;
}

namespace {

// The experiment around the loop: before each cycle the operator's torque (free motion) or the
// weight being hung on (hard contact); after it, one log row from the sim's truth.
class TrialHooks final : public LoopHooks {
 public:
  TrialHooks(const ExperimentConfig& config, int magnitude, int trial, sim::World& world, const Bilateral& system,
             Log& log)
      : config_(config),
        magnitude_(magnitude),
        trial_(trial),
        world_(world),
        system_(system),
        log_(log),
        leader_(world.arm("leader")),
        follower_(world.arm("follower")),
        lm_(leader_.model()),
        ws_(lm_),
        contact_(config.kind == ExperimentKind::kHardContact),
        weight_(contact_ ? config.WeightKg(magnitude) : 0.0),
        weight_link_(contact_ ? lm_.LinkIndex(config.weight_link) : -1),
        scale_(contact_ ? world.SensorAddress("kitchen_scale") : -1),
        weight_body_(contact_ ? world.PayloadId("leader", "weight") : -1),
        channels_{log.Index("t"), log.Index("q_l"), log.Index("q_f"), log.Index("dq_l"), log.Index("dq_f"),
                  log.Index("tau_h_hat"), log.Index("tau_e_hat"), log.Index("tau_h_true"), log.Index("tau_e_true"),
                  log.Index("scale"), log.Index("sat_l"), log.Index("sat_f")},
        passivity_(log) {
    human_.setZero(lm_.dof());
  }

  void BeforeCycle(const RunLoop&) override {
    t_ = world_.time();
    loaded_ = WeightLoaded(config_, t_);
    if (contact_) {
      world_.SetPayloadFraction(weight_body_, loaded_);
    } else {
      OperatorTorque(config_, magnitude_, trial_, t_, &human_);
      leader_.SetExternalJointTorque(human_);
    }
  }

  void AfterCycle(const RunLoop&) override {
    if (!log_.NewRow()) return;
    const auto& c = channels_;
    q_l_ = leader_.TrueQ();
    log_.Set(c[0], t_);
    log_.Set(c[1], q_l_);
    log_.Set(c[2], follower_.TrueQ());
    log_.Set(c[3], leader_.TrueDq());
    log_.Set(c[4], follower_.TrueDq());
    log_.Set(c[5], -*system_.leader().external_torque());
    log_.Set(c[6], *system_.follower().external_torque());
    if (contact_) {
      // The weights' gravity through the leader's Jacobian is the operator's torque.
      ForwardKinematics(lm_, ws_, q_l_);
      PointJacobian(lm_, ws_, weight_link_, config_.weight_offset, &J_);
      log_.Set(c[7], J_.topRows<3>().transpose() * Eigen::Vector3d(0, 0, -loaded_ * weight_ * kGravity));
      log_.Set(c[9], kScaleResolution * std::nearbyint(world_.data()->sensordata[scale_] / kScaleResolution));
    } else {
      log_.Set(c[7], human_);
      log_.Set(c[9], 0.0);
    }
    // The follower pushes on its surroundings with minus the contact torque it receives.
    log_.Set(c[8], -follower_.TrueContactTorque());
    SaturationFlags(system_.leader().saturated_joints(), lm_.dof(), &flags_);
    log_.Set(c[10], flags_);
    SaturationFlags(system_.follower().saturated_joints(), system_.follower().dof(), &flags_);
    log_.Set(c[11], flags_);
    passivity_.Record(system_, &log_);
  }

 private:
  const ExperimentConfig& config_;
  int magnitude_, trial_;
  sim::World& world_;
  const Bilateral& system_;
  Log& log_;
  sim::SimArm& leader_;
  sim::SimArm& follower_;
  const RobotModel& lm_;
  DynamicsWorkspace ws_;
  bool contact_;
  double weight_;
  int weight_link_, scale_, weight_body_;
  std::array<int, 12> channels_;
  PassivityRecorder passivity_;
  JointVector human_, q_l_, flags_;
  Jacobian J_;
  double t_ = 0, loaded_ = 1;
};

}  // namespace

TrialLog RunTrial(const ExperimentConfig& config, const std::string& controller, int magnitude, int trial,
                  const std::string& end_png, CycleObserver* observer) {
  sim::SceneConfig scene = LoadScene(ModelPath(config.scene));
  scene.seed = TrialSeed(config, magnitude, trial);
  for (auto& arm : scene.arms) arm.q_initial = config.start;
  if (config.kind == ExperimentKind::kHardContact) AddTrialWeight(config, magnitude, &scene.arms[0]);
  sim::World world(scene);
  Bilateral system(world, MakeBilateralConfig(config, controller));
  const std::size_t cycles = static_cast<std::size_t>(std::lround(config.duration / world.control_period()));
  TrialLog out;
  out.log = MakeTrialLog(world.arm("leader").dof(), cycles,
                         "evaluate " + config.name + ": trial " + controller + " m" + std::to_string(magnitude) + " t" +
                             std::to_string(trial),
                         config.duration);
  TrialHooks hooks(config, magnitude, trial, world, system, out.log);
  // Without an observer, the loop's own Run; with one, the same cycles one at a time, each
  // followed by the observer (the operator's input recomputed from the cycle's start time, as
  // the hooks applied it).
  const auto run = [&](LoopHooks* h) {
    if (observer == nullptr) {
      system.loop().Run(cycles, h);
      return;
    }
    CycleInfo info;
    info.cycles = cycles;
    JointVector tau_h = JointVector::Zero(world.arm("leader").dof());
    for (std::size_t c = 0; c < cycles; ++c) {
      info.cycle = c;
      info.t = world.time();
      system.Cycle(h);
      if (config.kind == ExperimentKind::kHardContact) {
        info.weight_kg = WeightLoaded(config, info.t) * config.WeightKg(magnitude);
      } else {
        OperatorTorque(config, magnitude, trial, info.t, &tau_h);
        info.operator_torque = &tau_h;
      }
      if (!observer->AfterCycle(world, info)) break;
    }
  };
  if (config.group_log_dir.empty()) {
    run(&hooks);
  } else {
    GroupLogRecorder recorder(system, static_cast<int>(cycles), GroupLogMeta(config, controller, scene.seed));
    HookChain both({&hooks, &recorder});
    run(&both);
    const std::string name = config.name + "_m" + std::to_string(magnitude) + "_t" + std::to_string(trial);
    WriteGroupLog((std::filesystem::path(config.group_log_dir) / GroupLogFolder(name, controller)).string(), recorder.log());
  }
  const RunLoop& loop = system.loop();
  out.faults = static_cast<int>(loop.faulted_cycles());
  out.fault_description = loop.DescribeFirstFault();
  out.first_fault = loop.first_fault();
  if (!end_png.empty()) {
    sim::OffscreenRenderer renderer(world.model(), 640, 480);
    sim::WritePng(end_png, renderer.Render(world.data(), config.camera));
  }
  return out;
}

}  // namespace s4c::scenarios
