// One full bilateral control cycle for an architecture (default 4c-DC): both sides'
// estimation, feed-forward, PID, supervisor and messages through the in-process link, without
// the physics. States are a smooth motion near the hard-contact pose. Prints the median, 99th
// and 99.9th percentiles and the maximum over 200,000 cycles (issue 4 targets: median < 5 us,
// p99.9 < 20 us; the control period is 2000 us).
//
// usage: bench_bilateral_cycle [architecture] [cycles]

#include <s4c/controller/teleop/arm_side.h>
#include <s4c/scenarios/bilateral.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/parameter_file.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

using namespace s4c;
using namespace s4c::scenarios;

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "4c-DC";
  const int cycles = argc > 2 ? std::atoi(argv[2]) : 200000;
  const char* arms[2] = {"leader", "follower"};
  std::unique_ptr<RobotModel> models[2];
  DynamicParameters params[2];
  std::unique_ptr<ArmSide> sides[2];
  for (int i = 0; i < 2; ++i) {
    const ArmFile file = LoadArmFile(ModelPath(std::string("wam/") + arms[i] + ".yaml"));
    models[i] = std::make_unique<RobotModel>(RobotModel::FromUrdfFile(file.urdf_path, file.chain));
    const ParameterFile p = LoadParameterFile(ModelPath(std::string("ident/") + arms[i] + "_coulomb.yaml"), *models[i]);
    Regressor regressor(*models[i], p.options);
    params[i] = p.Parameters(regressor, Estimate::kFeasible);
    params[i].coulomb.setZero();
    ArmSideConfig c;
    c.role = i == 0 ? Role::kLeader : Role::kFollower;
    c.architecture = ParseArchitecture(name);
    c.supervisor = DefaultSupervisor(*models[i]);
    sides[i] = std::make_unique<ArmSide>(*models[i], params[i], c, 0.002);
  }
  InProcessChannel to_follower(LinkConfig{}), to_leader(LinkConfig{});
  ArmState s[2] = {ArmState::Zero(4), ArmState::Zero(4)};
  Message in[2], out[2];
  JointVector tau[2];
  std::vector<double> us(cycles);
  for (int k = 0; k < cycles; ++k) {
    const double t = 0.002 * k;
    for (int i = 0; i < 2; ++i) {
      s[i].t = t;
      s[i].q << 0.1 * std::sin(t), 1.0 + 0.1 * std::sin(1.3 * t + i * 0.01), 0.05 * std::sin(0.7 * t), 2.14 + 0.1 * std::sin(t);
      s[i].dq << 0.1 * std::cos(t), 0.13 * std::cos(1.3 * t), 0.035 * std::cos(0.7 * t), 0.1 * std::cos(t);
      s[i].tau_cmd = tau[i].size() == 4 ? tau[i] : JointVector(JointVector::Zero(4));
    }
    const auto start = std::chrono::steady_clock::now();
    const bool got_l = to_leader.Receive(k, &in[0]);
    const bool got_f = to_follower.Receive(k, &in[1]);
    sides[0]->Update(s[0], got_l ? &in[0] : nullptr, &tau[0], &out[0]);
    sides[1]->Update(s[1], got_f ? &in[1] : nullptr, &tau[1], &out[1]);
    to_follower.Send(out[0], k);
    to_leader.Send(out[1], k);
    us[k] = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  }
  std::vector<double> sorted(us.begin() + cycles / 10, us.end());  // skip the warm-up
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double p) { return sorted[std::min(sorted.size() - 1, static_cast<size_t>(p * sorted.size()))]; };
  std::printf("%s, one bilateral cycle (both sides), %zu cycles after warm-up:\n", name.c_str(), sorted.size());
  std::printf("  median %.2f us   p99 %.2f us   p99.9 %.2f us   max %.2f us   (budget 2000 us: median is %.2f %%)\n",
              pct(0.5), pct(0.99), pct(0.999), sorted.back(), 100.0 * pct(0.5) / 2000.0);
  return 0;
}
