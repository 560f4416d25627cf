// Long free-motion runs at Cf = 0.3 (docs/stability.md, "Long runs"): minutes of simulated time
// in seconds of wall time. The trial with the fastest motion that does not fault settles into a
// periodic motion with nothing growing; the one fault of the file's trials is the leader's
// velocity guard reached by the motion the operator commands, with the arms together, not a
// runaway.

#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/scoring.h>
#include "tests/support/scenario_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace s4c::scenarios {
namespace {

using s4c::testing::ScenarioFile;

struct Window {
  double max_speed[4] = {0, 0, 0, 0};  // max |dq_l| per joint [rad/s]
  double max_error = 0;                // max |q_l - q_f| over the joints [rad]
  double mean_q1 = 0;                  // mean leader J1 [rad]
};

Window Over(const Log& log, double from, double to) {
  const int t = log.Index("t"), ql = log.Index("q_l"), qf = log.Index("q_f"), dql = log.Index("dq_l");
  Window w;
  int n = 0;
  for (std::size_t r = 0; r < log.rows(); ++r) {
    const double time = log.Value(t, r);
    if (time < from || time >= to) continue;
    for (int j = 0; j < 4; ++j) {
      w.max_speed[j] = std::max(w.max_speed[j], std::abs(log.Value(dql, r, j)));
      w.max_error = std::max(w.max_error, std::abs(log.Value(ql, r, j) - log.Value(qf, r, j)));
    }
    w.mean_q1 += log.Value(ql, r, 0);
    ++n;
  }
  w.mean_q1 /= std::max(n, 1);
  return w;
}

TEST(LongRun, FreeMotionAtCf03RunsTwoMinutesWithNothingGrowing) {
  ExperimentConfig e = LoadExperiment(ScenarioFile("free_motion_cf0.3.yaml"));
  e.duration = 120.0;
  // Magnitude 1, trial 2: J3 reaches 2.5 rad/s in its first 30 s, the closest to the 3 rad/s
  // guard of the trials that do not fault.
  const TrialLog log = RunTrial(e, "4c-DC", 1, 2);
  const TrialMetrics m = Score(e, log);
  EXPECT_EQ(log.faults, 0) << log.fault_description;
  EXPECT_GT(m.min_energy, -kPassivityTolerance);
  EXPECT_LT(m.max_position_error, 0.03);
  // The operator's sinusoids (0.5, 0.5, 0.6, 0.7 Hz) repeat every 10 s; once the start-up is
  // over the arms repeat with them: the last 30 s are no faster and track no worse than
  // 30-60 s. A growing mode, a drifting filter or estimator state would show here.
  const Window early = Over(log.log, 30, 60), late = Over(log.log, 90, 120);
  for (int j = 0; j < 4; ++j) EXPECT_LE(late.max_speed[j], early.max_speed[j] + 0.02) << "J" << j + 1;
  EXPECT_LE(late.max_error, 1.1 * early.max_error);
  // What does accumulate: J1 (no gravity, nothing restores it) ratchets at a few mrad/s under
  // the zero-mean torques. Bounded here; a faster drift would reach J1's limit within a run.
  const double drift = (late.mean_q1 - early.mean_q1) / 60.0;
  EXPECT_LT(std::abs(drift), 0.01) << "J1 drift " << drift << " rad/s";
}

TEST(LongRun, TheFaultAtCf03IsTheVelocityGuardReachedByCommandedMotion) {
  ExperimentConfig e = LoadExperiment(ScenarioFile("free_motion_cf0.3.yaml"));
  e.duration = 8.0;
  const TrialLog log = RunTrial(e, "4c-DC", 1, 0);
  ASSERT_GT(log.faults, 0) << "the file's one faulting trial ran through";
  EXPECT_NE(log.fault_description.find("leader: velocity limit at joint 4"), std::string::npos) << log.fault_description;
  // Up to the fault the arms move together (a runaway of the bilateral loop opens q_l - q_f
  // first) and both reach the guard's 1.5 x 2 rad/s at J4.
  const Log& L = log.log;
  const int t = L.Index("t"), dql = L.Index("dq_l"), dqf = L.Index("dq_f");
  std::size_t at = 0;
  while (at < L.rows() && std::abs(L.Value(dql, at, 3)) < 0.99 * 3.0) ++at;
  ASSERT_LT(at, L.rows());
  const double t_fault = L.Value(t, at);
  EXPECT_GT(t_fault, 5.0);
  EXPECT_LT(Over(L, e.analysis_start, t_fault).max_error, 0.01);
  EXPECT_GT(std::abs(L.Value(dqf, at, 3)), 0.97 * 3.0);
}

}  // namespace
}  // namespace s4c::scenarios
