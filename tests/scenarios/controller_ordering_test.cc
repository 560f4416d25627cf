// Regression guard on the paper's comparison: the ordering of the six controllers on free-motion
// tracking, leader impedance and maximum transmittable impedance Z11, from short trials (one per
// magnitude, 4 s). The orderings are those the full `s4c evaluate` measures (docs/teleoperation.md);
// controllers within one group are within a few percent of each other there and may swap.
// Free motion runs at Cf = 0.3, where the simulated four-channel controllers are stable
// (free_motion_cf0.3.yaml says why), hard contact at the paper's Cf = 0.5.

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

TEST_F(ControllerOrdering, FreeMotionTracking) {
  ExpectOrder(Means(0, &TrialMetrics::tracking_nrmse, 1),
              {{"4c-DC"}, {"2c-DC"}, {"4c-GC"}, {"2c-GC-FF", "2c-GC-LFB"}, {"2c-GC"}}, false, "J2 tracking NRMSE");
  ExpectOrder(Means(0, &TrialMetrics::tracking_nrmse, 3), {{"4c-DC"}, {"2c-DC"}, {"4c-GC", "2c-GC-FF", "2c-GC-LFB"}, {"2c-GC"}},
              false, "J4 tracking NRMSE");
}

TEST_F(ControllerOrdering, LeaderImpedance) {
  ExpectOrder(Means(0, &TrialMetrics::leader_impedance, 1),
              {{"4c-DC"}, {"2c-DC"}, {"2c-GC-FF"}, {"2c-GC-LFB"}, {"4c-GC"}, {"2c-GC"}}, false, "J2 leader impedance");
  ExpectOrder(Means(0, &TrialMetrics::leader_impedance, 3), {{"4c-DC"}, {"2c-DC", "2c-GC-FF", "2c-GC-LFB", "4c-GC"}, {"2c-GC"}},
              false, "J4 leader impedance");
}

TEST_F(ControllerOrdering, MaximumTransmittableImpedance) {
  ExpectOrder(Means(1, &TrialMetrics::z11, 1), {{"4c-DC", "4c-GC"}, {"2c-GC", "2c-DC", "2c-GC-LFB"}, {"2c-GC-FF"}}, true,
              "J2 Z11");
  ExpectOrder(Means(1, &TrialMetrics::z11, 3), {{"4c-DC"}, {"4c-GC"}, {"2c-DC"}, {"2c-GC", "2c-GC-LFB"}, {"2c-GC-FF"}}, true,
              "J4 Z11");
}

}  // namespace
}  // namespace s4c::scenarios
