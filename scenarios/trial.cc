// One transparency trial in the lockstep sim: the operator torque or the hung weight, the log.

#include <s4c/scenarios/experiments.h>

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/offscreen_renderer.h>

#include <yaml-cpp/yaml.h>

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
constexpr double kPayloadLimit = 4.0;                 // kg, the 4-DOF WAM's

}  // namespace

TrialLog RunTrial(const ExperimentConfig& config, const std::string& controller, int magnitude, int trial,
                  const std::string& end_png) {
  sim::SceneConfig scene = LoadScene(ModelPath(config.scene));
  scene.seed = config.seed * 1000u + static_cast<unsigned>(magnitude) * 10u + static_cast<unsigned>(trial);
  for (auto& arm : scene.arms) arm.q_initial = config.start;
  const bool contact = config.kind == ExperimentKind::kHardContact;
  double weight = 0;
  if (contact) {
    weight = config.weights[magnitude];
    sim::Payload p;
    p.name = "weight";
    p.link = config.weight_link;
    p.pos = config.weight_offset;
    p.mass = weight;
    scene.arms[0].payloads.push_back(p);
  }
  sim::World world(scene);
  Bilateral system(world, MakeBilateralConfig(config, controller));
  sim::SimArm& leader = world.arm("leader");
  sim::SimArm& follower = world.arm("follower");
  const RobotModel& lm = leader.model();
  DynamicsWorkspace ws(lm);
  const int weight_link = contact ? lm.LinkIndex(config.weight_link) : -1;
  const int scale = contact ? world.SensorAddress("kitchen_scale") : -1;
  const int weight_body = contact ? world.PayloadId("leader", "weight") : -1;

  const size_t cycles = static_cast<size_t>(std::lround(config.duration / world.control_period()));
  TrialLog log;
  for (auto* v : {&log.q_l, &log.q_f, &log.dq_l, &log.dq_f, &log.tau_h_hat, &log.tau_e_hat, &log.tau_h_true, &log.tau_e_true}) v->reserve(cycles);
  log.t.reserve(cycles);
  log.scale_newton.reserve(cycles);
  // Operator torque phases differ per trial.
  JointVector phase(4);
  for (int j = 0; j < 4; ++j) phase(j) = 0.7 * trial + 1.3 * j;
  JointVector human = JointVector::Zero(4);
  Jacobian J;
  for (size_t c = 0; c < cycles; ++c) {
    const double t = world.time();
    // The weight is hung on the tool over load_time, so the leader's truth has a range.
    const double loaded = config.load_time > 0 ? std::min(1.0, t / config.load_time) : 1.0;
    if (contact) world.SetPayloadFraction(weight_body, loaded);
    if (!contact) {
      for (int j = 0; j < 4; ++j)
        human(j) = config.amplitudes[magnitude](j) * std::sin(2 * M_PI * config.frequencies(j) * t + phase(j));
      leader.SetExternalJointTorque(human);
    }
    if (system.Cycle() == Status::kFault) {
      if (log.fault_cycle < 0) {
        log.fault_cycle = static_cast<long>(c);
        log.fault_description = DescribeFault(system, t);
      }
      ++log.faults;
    }
    log.t.push_back(t);
    log.q_l.push_back(leader.TrueQ());
    log.q_f.push_back(follower.TrueQ());
    log.dq_l.push_back(leader.TrueDq());
    log.dq_f.push_back(follower.TrueDq());
    log.tau_h_hat.push_back(-system.leader().tau_ext());
    log.tau_e_hat.push_back(system.follower().tau_ext());
    if (contact) {
      // The weights' gravity through the leader's Jacobian is the operator's torque.
      ForwardKinematics(lm, ws, leader.TrueQ());
      PointJacobian(lm, ws, weight_link, config.weight_offset, &J);
      log.tau_h_true.push_back(J.topRows<3>().transpose() * Eigen::Vector3d(0, 0, -loaded * weight * kGravity));
      log.scale_newton.push_back(kScaleResolution * std::nearbyint(world.data()->sensordata[scale] / kScaleResolution));
    } else {
      log.tau_h_true.push_back(human);
      log.scale_newton.push_back(0.0);
    }
    // The follower pushes on its surroundings with minus the contact torque it receives.
    log.tau_e_true.push_back(-follower.TrueContactTorque());
  }
  if (!end_png.empty()) {
    sim::OffscreenRenderer renderer(world.model(), 640, 480);
    sim::WritePng(end_png, renderer.Render(world.data(), config.camera));
  }
  return log;
}

void TrialLog::WriteCsv(const std::string& path) const {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw Error(path + ": cannot write the trial log");
  std::fprintf(f.get(), "t");
  for (const char* g : {"q_l", "q_f", "tau_h_hat", "tau_e_hat", "tau_h_true", "tau_e_true"})
    for (int j = 1; j <= 4; ++j) std::fprintf(f.get(), ",%s%d", g, j);
  std::fprintf(f.get(), ",scale_N\n");
  for (size_t k = 0; k < t.size(); ++k) {
    std::fprintf(f.get(), "%.3f", t[k]);
    for (const auto* v : {&q_l, &q_f, &tau_h_hat, &tau_e_hat, &tau_h_true, &tau_e_true})
      for (int j = 0; j < 4; ++j) std::fprintf(f.get(), ",%.6g", (*v)[k](j));
    std::fprintf(f.get(), ",%.5g\n", scale_newton[k]);
  }
}

}  // namespace s4c::scenarios
