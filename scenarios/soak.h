#pragma once
// The soak run (`s4c soak`): minutes to hours of simulated teleoperation with a randomized
// operator, checked as it goes and summarized, never logged in full, so memory stays flat with
// duration.
//  - free motion: one long run per controller on the free-motion scenario's arms and settings;
//    the operator's torque on each joint is low-passed Gaussian noise (seeded), its RMS half the
//    scenario's first amplitude row, plus a weak spring to the start pose (an operator keeps the
//    arm in a working region), clipped at that row: the hand wanders at the speeds of the
//    transparency trials without repeating a period;
//  - door: back-to-back door-opening episodes on the door scenario, each with the operator's hand
//    (K, D, m) drawn inside the ranges docs/door.md cites, and the last waypoint held for a random
//    time: a door held open as well as a door opened.
// Checked per controller: the two-port's energy E(t) = integral(tau_h . dq_l - tau_e . dq_f) dt
// with the sim's true torques (its minimum against a stated bound), supervisor faults, MuJoCo
// warnings; per run: peak memory (getrusage) and resident memory at every progress step.

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/experiments.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace s4c::scenarios {

struct SoakOptions {
  double duration = 600.0;  ///< simulated seconds per controller and part [s]
  std::vector<std::string> controllers{"2c-GC", "4c-DC"};
  std::vector<std::string> parts{"free_motion", "door"};
  std::uint64_t seed = 1;
  std::string free_scenario = "scenarios/free_motion_cf0.3.yaml";
  std::string door_scenario = "scenarios/door.yaml";
  /// Longest random hold of the door's last waypoint after each episode's plan [s].
  double door_hold = 60.0;
  /// false: every door episode with the file's hand and exactly `door_hold` of hold (the
  /// long-hold study of docs/door.md).
  bool randomize_hand = true;
  /// The two-port may give out at most this much energy over a run (min E > -energy_bound) [J].
  /// A free-motion run starts and ends with the arms moving freely, so a passive teleoperator's
  /// E(t) only falls by what its PID integrators and filter states hold: well under a joule.
  double energy_bound = 0.5;
  /// Simulated seconds between progress reports and memory samples [s].
  double report_every = 60.0;
  /// Throws ConfigError naming the flag (durations positive and finite, known parts, ...).
  void Validate() const;
};

/// One faulted episode of a soak run.
struct SoakFault {
  int episode = 0;          ///< 1-based, in the run
  double start = 0;         ///< when the episode started, in the run's simulated time [s]
  /// The operator hand of a door episode: stiffness [N/m], damping [N s/m], mass [kg]; NaN for
  /// free motion, which has no hand model.
  double hand_stiffness = 0, hand_damping = 0, hand_mass = 0;
  std::string description;  ///< RunLoop::DescribeFirstFault of the episode
};

/// Faulted episodes a run lists in soak.json and soak.md; the rest are counted. A run that
/// faults every few seconds for hours would otherwise write a summary of millions of lines,
/// and the first 100 already show the pattern (the hands' ranges, the joint, the time).
constexpr std::size_t kSoakListedFaults = 100;

/// One (part, controller) of a soak.
struct SoakRun {
  std::string part, controller;
  double simulated_seconds = 0;
  int episodes = 0;            ///< worlds built (door episodes; free motion: 1 + restarts after a fault)
  int faulted_episodes = 0;
  std::string first_fault;     ///< RunLoop::DescribeFirstFault of the first faulted episode
  /// Every faulted episode, in order, up to kSoakListedFaults (NoteSoakFault).
  std::vector<SoakFault> faults;
  int unlisted_faults = 0;     ///< faulted episodes past kSoakListedFaults
  double min_energy = 0;       ///< lowest E(t) of any episode [J] (each starts at 0)
  double final_energy = 0;     ///< E at the end of the last episode [J]
  int mujoco_warnings = 0;
  double max_position_error = 0;  ///< max |q_l - q_f| over the run [rad]
  double max_operator_torque = 0; ///< largest |tau_h| applied [N m] (free motion)
  /// Door: per episode the angle at the end of the plan and at the end of the hold [rad].
  std::vector<std::pair<double, double>> door_angles;
  /// Door: at every report, (time in the episode [s], door angle [rad], normal force on the
  /// follower's upper arm [N], on its forearm [N]).
  std::vector<std::array<double, 4>> door_trace;
  /// Door: the first time in an episode the upper arm (link 3) touched after the plan's end, -1
  /// if never [s] (the long hold of docs/door.md).
  double upper_arm_touch_after_plan = -1;
  bool passed(double energy_bound) const { return faulted_episodes == 0 && min_energy > -energy_bound && mujoco_warnings == 0; }
};

/// Counts a faulted episode of `run` and lists it while fewer than kSoakListedFaults are
/// (first_fault keeps the first's one-line summary).
void NoteSoakFault(SoakRun* run, const SoakFault& fault);

struct SoakResult {
  SoakOptions options;
  std::vector<SoakRun> runs;
  double wall_seconds = 0;
  double peak_rss_mb = 0;                        ///< getrusage ru_maxrss at the end [MB]
  std::vector<std::pair<double, double>> rss_mb; ///< (simulated s so far, resident MB) per report
  bool passed() const;
};

/// Runs the soak; `progress(fraction, label)` about every `report_every` simulated seconds.
SoakResult RunSoak(const SoakOptions& options, const std::function<void(double, const std::string&)>& progress = {});

/// soak.json: options, per run its figures, memory.
nlohmann::json SoakJson(const SoakResult& result);
/// soak.md, rendered from soak.json.
std::string SoakMarkdown(const nlohmann::json& soak);
/// Writes soak.json and soak.md into `out` (each to a temporary, then renamed; a write error
/// throws naming the file).
void WriteSoak(const std::string& out, const SoakResult& result);

}  // namespace s4c::scenarios
