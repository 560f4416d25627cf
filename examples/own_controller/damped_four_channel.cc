// A researcher's own bilateral controller, built out of tree against the installed s4c package
// and evaluated like the built-in ones.
//
// "4c-DC-damped": the paper's four-channel controller (eq. 26) plus viscous damping injected on
// the leader, tau_l = 4c-DC - B dq_l. In the sim, 4c-DC at the paper's Cf = 0.5 runs away in
// free motion (a growing oscillation between the arms' J4); damping on the operator's side is a
// classic remedy, paid for in leader impedance. The program registers the controller under its
// own name, runs the free-motion and hard-contact scenarios for 2c-GC, 4c-DC and itself with the
// library's trial runner, scoring and report, and writes the results folder.
//
//   damped_four_channel [OUT] [--quick] [--damping B1,B2,B3,B4]
//     OUT: results folder (default ./own_controller_results); --quick: one trial per magnitude
//     (for CI); --damping: the leader's joint damping [N m s/rad] (default 2,2,1,2).

#include <s4c/controller/teleop/arm_side.h>
#include <s4c/controller/teleop/registry.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/evaluation.h>
#include <s4c/scenarios/experiments.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

namespace {

// The built-in 4c-DC arm side, and on the leader a damping torque -B dq on top of it. Real-time
// rules as every Controller: no allocation, no exceptions, outputs checked.
class DampedFourChannel final : public s4c::Controller {
 public:
  DampedFourChannel(const s4c::ArmSideContext& c, const s4c::JointVector& damping)
      : side_(c.model, c.params, Config(c), c.period), damping_(damping), limit_(c.config.supervisor.torque_limit),
        leader_(c.role == s4c::Role::kLeader) {}

  int dof() const noexcept override { return side_.dof(); }
  void Reset(const s4c::ArmState& state) noexcept override { side_.Reset(state); }
  s4c::Status Update(const s4c::ArmState& state, const s4c::Message* in, s4c::JointVector* tau,
                     s4c::Message* out) noexcept override {
    const s4c::Status s = side_.Update(state, in, tau, out);
    if (s == s4c::Status::kFault || !leader_ || !side_.linked()) return s;
    *tau -= damping_.cwiseProduct(state.dq);
    // The damping can push the torque past the arm's limits: saturate as the side does.
    return s4c::Saturate(tau, limit_) == s4c::Status::kLimit ? s4c::Status::kLimit : s;
  }
  s4c::Fault fault() const noexcept override { return side_.fault(); }
  int fault_joint() const noexcept override { return side_.fault_joint(); }
  const s4c::JointVector* external_torque() const noexcept override { return side_.external_torque(); }

 private:
  static s4c::ArmSideConfig Config(const s4c::ArmSideContext& c) {
    s4c::ArmSideConfig config = c.config;
    config.role = c.role;
    config.architecture = s4c::Architecture::k4cDC;
    return config;
  }
  s4c::ArmSide side_;
  s4c::JointVector damping_, limit_;
  bool leader_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string out = "own_controller_results", damping_text = "2,2,1,2";
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--damping") == 0 && i + 1 < argc) {
      damping_text = argv[++i];
    } else if (std::strcmp(argv[i], "--help") == 0 || argv[i][0] == '-') {
      std::printf("usage: %s [OUT] [--quick] [--damping B1,B2,B3,B4]\n", argv[0]);
      return std::strcmp(argv[i], "--help") == 0 ? 0 : 2;
    } else {
      out = argv[i];
    }
  }
  try {
    // This program is not in the package's bin/: tell the library where the package's data is.
    s4c::scenarios::SetDataDir(S4C_DATA_DIR);
    // J1-J4 damping [N m s/rad], one value per joint, >= 0.
    const s4c::JointVector damping = s4c::scenarios::ParseVector(damping_text, "--damping");
    if (damping.size() != 4 || (damping.array() < 0).any())
      throw s4c::ConfigError("--damping: expected 4 values >= 0, found '" + damping_text + "'");
    s4c::RegisterController("4c-DC-damped", [damping](const s4c::ArmSideContext& c) -> std::unique_ptr<s4c::Controller> {
      return std::make_unique<DampedFourChannel>(c, damping);
    });
    std::vector<s4c::scenarios::ExperimentConfig> experiments;
    for (const char* file : {"scenarios/free_motion.yaml", "scenarios/hard_contact.yaml"}) {
      s4c::scenarios::ExperimentConfig e = s4c::scenarios::LoadExperiment(s4c::scenarios::ModelPath(file));
      e.controllers = {"2c-GC", "4c-DC", "4c-DC-damped"};
      if (quick) e.trials = 1;
      e.Validate();
      experiments.push_back(e);
    }
    const auto result = s4c::scenarios::RunEvaluation(experiments, out, [](int done, int total, const std::string& label) {
      std::fprintf(stderr, "  %d/%d %s\n", done, total, label.c_str());
    });
    const std::string note = s4c::scenarios::WriteEvaluationReport(out, result);
    if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
    // The headline: faults and free-motion J4 tracking of each controller.
    for (std::size_t e = 0; e < result.experiments.size(); ++e) {
      std::printf("%s:\n", result.experiments[e].name.c_str());
      for (const auto& c : result.experiments[e].controllers) {
        int trials = 0, faulted = 0;
        for (const auto& t : result.trials[e])
          if (t.controller == c) ++trials, faulted += t.faults > 0;
        std::printf("  %-14s %d of %d trials faulted\n", c.c_str(), faulted, trials);
      }
    }
    std::printf("wrote %s/report.md\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "damped_four_channel: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
