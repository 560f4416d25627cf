#pragma once
// `s4c delay-sweep`: the bilateral controllers under a delayed link, with the passivity
// controller off and on (controller/teleop/passivity.h). Every controller runs free motion and
// hard contact at each one-way delay of the grid (with the same jitter and loss at every
// point), and optionally the door study at 0, 20 and 50 ms; each run is scored as `s4c
// evaluate` (or `s4c door`) scores it, and the results folder holds metrics.json, a CSV of the
// runs, report.md rendered from metrics.json alone, and the figures (plot_delay_sweep.py).
//
// Two settings are the sweep's, not the scenario file's, at every run: the link's delay,
// jitter and loss, and each side's link_policy.max_delay, raised to kSweepMaxDelay where the
// file's is lower. Below it a side would hold its arm (unlinked) as soon as the measured
// one-way delay passes it, and the sweep would measure the hold, not the law.

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/jobs.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace s4c::scenarios {

/// link_policy.max_delay of every sweep run [s]: above the 512 ms the in-process queue can hold
/// (InProcessChannel::kCapacity), so no delay the link can carry makes a side hold.
constexpr double kSweepMaxDelay = 1.0;
/// The door study's delays [ms], one way.
inline const std::vector<double> kDoorDelaysMs{0.0, 20.0, 50.0};

struct DelaySweepOptions {
  std::string free_scenario = "scenarios/free_motion_cf0.3.yaml";
  std::string contact_scenario = "scenarios/hard_contact.yaml";
  std::string door_scenario = "scenarios/door.yaml";
  std::vector<double> delays_ms{0, 10, 20, 50, 100, 150, 200};  ///< one way, multiples of the 2 ms cycle
  double jitter_ms = 0;  ///< extra delay, uniform 0..jitter, a multiple of the cycle
  double loss = 0;       ///< probability that a message is lost, 0 <= loss < 1
  std::vector<std::string> controllers{"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"};
  std::vector<bool> passivity{false, true};  ///< the passivity controller off, on
  int trials = 1;        ///< trials 0..trials-1 of the magnitude
  int magnitude = 1;     ///< of both scenario files
  double duration = 0;   ///< per trial [s]; 0: each file's
  bool door = false;     ///< also the door study at kDoorDelaysMs
  double door_duration = 0;  ///< per door run [s]; 0: the door file's
  bool logs = false;     ///< write every trial's log to <out>/trials/
};

/// One point of the grid, the link and the passivity controller of its runs.
struct DelayPoint {
  double delay_ms = 0, jitter_ms = 0, loss = 0;
  bool passivity = false;
};

/// `bilateral` with the link and passivity controller of `point` (period: the control period
/// [s]): delay and jitter in cycles, the loss, both sides' passivity controller, both sides'
/// max_delay raised to kSweepMaxDelay.
void ApplyDelayPoint(const DelayPoint& point, double period, BilateralConfig* bilateral);

/// The first fault of a run as metrics.json records it (RunLoop's FirstFault): which side,
/// what, at which joint (1-based, 0: none) and when.
struct FaultSummary {
  bool happened = false;
  std::string side;   ///< "leader", "follower" or "clock"
  std::string what;   ///< e.g. "velocity limit"
  int joint = 0;
  double time = 0;    ///< [s]
};

struct DelayRun {
  std::string experiment;  ///< the scenario's name (free_motion_cf0.3, hard_contact) or "door"
  DelayPoint point;
  TrialMetrics metrics;    ///< transparency runs (controller, magnitude, trial set)
  DoorMetrics door;        ///< door runs (door.controller set)
  bool door_run = false;
  bool stable = false;     ///< TrialMetrics::stable, or DoorRunStable for the door
  double max_separation = 0;  ///< door: largest |q_l - q_f| [rad]
  FaultSummary fault;
  std::string csv;         ///< the trial's log, relative to the output folder, if written
};

struct DelaySweepResult {
  DelaySweepOptions options;
  std::vector<ExperimentConfig> experiments;  ///< as run (duration, controllers set)
  DoorStudyConfig door;                       ///< as run, if options.door
  std::vector<DelayRun> runs;
  double wall_seconds = 0;
};

/// Checks the options against the files and the stated limits (controller/limits.h) before
/// anything runs: each delay and the jitter a non-negative multiple of the control period,
/// within the link's queue; loss in [0, 1); each axis at most limits::kMaxSweepValues values
/// and the grid at most limits::kMaxSweepGridPoints runs; known controllers; the magnitude of
/// both files; trials and duration in range. Returns the experiments as they will run, and the
/// door study into `door` (may be null) when options.door. Throws ConfigError naming the option,
/// what it expects and what it found.
std::vector<ExperimentConfig> PrepareDelaySweep(const DelaySweepOptions& options, DoorStudyConfig* door = nullptr);

/// PrepareDelaySweep's experiments and door study with the options (delays sorted) as
/// RunDelaySweep runs them; no runs.
DelaySweepResult PlanDelaySweep(const DelaySweepOptions& options);
/// The sweep's jobs, one per run, in the order of metrics.json: "<experiment>/<controller> PC
/// <off|on> <delay> ms t<trial>", then "door/<controller> PC <off|on> <delay> ms".
std::vector<std::string> DelaySweepJobNames(const DelaySweepResult& planned);

/// Runs the grid: experiment, controller, passivity off/on, delay, trial (then the door study),
/// one job per run, on `parallel.workers` threads; the runs are in that order whatever the
/// number of workers. Writes the trial logs under `out`/trials/ if options.logs.
/// `progress(done, total, label)` after each run.
DelaySweepResult RunDelaySweep(const DelaySweepOptions& options, const std::string& out = "",
                               const std::function<void(int, int, const std::string&)>& progress = {},
                               const Parallel& parallel = {});

/// metrics.json of a delay sweep: the options, each experiment's settings (Cf) and every run.
nlohmann::json DelaySweepMetrics(const DelaySweepResult& result);
/// report.md rendered from DelaySweepMetrics alone. `plots`: whether the figures were drawn.
std::string DelaySweepReport(const nlohmann::json& metrics, bool plots);
/// metrics.json, delay_sweep.csv, the figures (matplotlib) and report.md in `out`. Returns a
/// note about the plots (empty when drawn).
std::string WriteDelaySweepReport(const std::string& out, const DelaySweepResult& result);
/// The same from the metrics (a merge of shards: DelaySweepMetrics of the plan with the shards'
/// runs).
std::string WriteDelaySweepReport(const std::string& out, const nlohmann::json& metrics);

}  // namespace s4c::scenarios
