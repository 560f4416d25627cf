// Regression guard on the paper's comparison: the ordering of the six controllers on free-motion
// tracking, leader impedance and maximum transmittable impedance Z11, from short trials (one per
// magnitude, 4 s). The orderings are those the full `s4c evaluate` measures (docs/teleoperation.md);
// controllers within one group are within a few percent of each other there and may swap.
// Free motion runs at Cf = 0.3 (at the paper's 0.5 the simulated four-channel controllers run
// away in free motion: docs/stability.md), hard contact at the paper's Cf = 0.5.

#include <s4c/scenarios/evaluation.h>
#include <s4c/scenarios/experiments.h>
#include "tests/support/scenario_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace s4c::scenarios {
namespace {

namespace fs = std::filesystem;

using testing::ScenarioFile;

using Groups = std::vector<std::vector<std::string>>;

class ControllerOrdering : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<ExperimentConfig> experiments = {LoadExperiment(ScenarioFile("free_motion_cf0.3.yaml")),
                                                 LoadExperiment(ScenarioFile("hard_contact.yaml"))};
    for (auto& e : experiments) {
      e.trials = 1;
      e.duration = 4.0;
      e.Validate();
    }
    result_ = RunEvaluation(experiments, "");
  }

  // Mean over the experiment's trials of `field` at `joint`, per controller; fails on a fault.
  static std::map<std::string, double> Means(int experiment, JointVector TrialMetrics::*field, int joint) {
    std::map<std::string, double> sum;
    std::map<std::string, int> n;
    for (const TrialMetrics& t : result_.trials[experiment]) {
      EXPECT_EQ(t.faults, 0) << t.controller << " magnitude " << t.magnitude << ": " << t.fault_description;
      sum[t.controller] += (t.*field)(joint);
      ++n[t.controller];
    }
    for (auto& [c, s] : sum) s /= n[c];
    return sum;
  }

  // Every controller of a group is better than every controller of the later groups.
  static void ExpectOrder(const std::map<std::string, double>& v, const Groups& best_first, bool higher_is_better,
                          const std::string& what) {
    for (size_t a = 0; a < best_first.size(); ++a)
      for (size_t b = a + 1; b < best_first.size(); ++b)
        for (const auto& better : best_first[a])
          for (const auto& worse : best_first[b]) {
            const double x = v.at(better), y = v.at(worse);
            EXPECT_TRUE(higher_is_better ? x > y : x < y)
                << what << ": expected " << better << " (" << x << ") ahead of " << worse << " (" << y << ")";
          }
  }

  static EvaluationResult result_;
};
EvaluationResult ControllerOrdering::result_;

// Orderings measured on the experiments' arms (light-link leader, follower with its hand) by
// `s4c evaluate scenarios/free_motion_cf0.3.yaml scenarios/hard_contact.yaml` (six trials):
// J2 tracking 4c-DC 1.01 (its five trials without a fault), 2c-GC-FF 1.15, 2c-DC 1.50, 4c-GC 1.52,
// 2c-GC-LFB 1.89, 2c-GC 2.59 %;
// J2 leader impedance 2c-GC-FF 19, 4c-DC 30, 2c-DC 35, 2c-GC-LFB 42, 4c-GC 52, 2c-GC 61 N m/rad.
// On the light leader the operator's torque fed forward (2c-GC-FF) lowers the impedance more
// than the dynamics compensation does: the leader's own dynamics are small next to it.
TEST_F(ControllerOrdering, FreeMotionTracking) {
  ExpectOrder(Means(0, &TrialMetrics::tracking_nrmse, 1),
              {{"4c-DC"}, {"2c-GC-FF"}, {"2c-DC", "4c-GC", "2c-GC-LFB"}, {"2c-GC"}}, false, "J2 tracking NRMSE");
  ExpectOrder(Means(0, &TrialMetrics::tracking_nrmse, 3), {{"4c-DC", "2c-GC-FF"}, {"4c-GC", "2c-DC", "2c-GC-LFB"}, {"2c-GC"}},
              false, "J4 tracking NRMSE");
}

TEST_F(ControllerOrdering, LeaderImpedance) {
  ExpectOrder(Means(0, &TrialMetrics::leader_impedance, 1),
              {{"2c-GC-FF"}, {"4c-DC", "2c-DC"}, {"2c-GC-LFB", "4c-GC"}, {"2c-GC"}}, false, "J2 leader impedance");
  ExpectOrder(Means(0, &TrialMetrics::leader_impedance, 3), {{"2c-GC-FF"}, {"4c-DC", "2c-DC"}, {"2c-GC-LFB", "4c-GC"}, {"2c-GC"}},
              false, "J4 leader impedance");
}

// J4's Z11 on the project's hard contact is not a robust ordering on the light leader: its J4
// stiction (0.73 N m) holds part of the weight, the tracking error in the denominator is a few
// encoder counts, and the six trials scatter by half their mean; only the four-channel lead over
// the force-fed baselines is stable.
TEST_F(ControllerOrdering, MaximumTransmittableImpedance) {
  ExpectOrder(Means(1, &TrialMetrics::z11, 1), {{"4c-DC", "4c-GC"}, {"2c-GC", "2c-DC", "2c-GC-LFB"}, {"2c-GC-FF"}}, true,
              "J2 Z11");
  ExpectOrder(Means(1, &TrialMetrics::z11, 3), {{"4c-DC"}, {"2c-GC-LFB", "2c-GC-FF"}}, true, "J4 Z11");
}

}  // namespace
}  // namespace s4c::scenarios
