#pragma once
// `s4c evaluate`: every controller on every trial of the scenario files, scored, compared
// (Welch's t-test between every pair of controllers), and written as one results folder:
// per-trial CSV logs, metrics.json, report.md (metric tables, the paper's Table III and claims,
// rendered from metrics.json), bar charts.

#include <s4c/scenarios/claims.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/jobs.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace s4c::scenarios {

struct EvaluationResult {
  std::vector<ExperimentConfig> experiments;
  std::vector<std::vector<TrialMetrics>> trials;  ///< per experiment
  /// Per experiment, controller -> the end frame of its first trial written by this run
  /// (relative to the output folder).
  std::vector<std::map<std::string, std::string>> end_frames;
  double wall_seconds = 0;
};

/// The evaluation's jobs, one per trial, in the order of metrics.json: experiment, controller,
/// magnitude, trial; named "<experiment>/<controller>_m<magnitude>_t<trial>".
std::vector<std::string> EvaluationJobNames(const std::vector<ExperimentConfig>& experiments);

/// Runs the experiments (the jobs of `parallel.shard`, on `parallel.workers` threads); writes
/// trial CSVs under out/trials/ when `out` is not empty. `progress(done, total, label)` after
/// each trial. The result holds the trials run, in job order, whatever the number of workers.
EvaluationResult RunEvaluation(const std::vector<ExperimentConfig>& experiments, const std::string& out,
                               const std::function<void(int, int, const std::string&)>& progress = {},
                               const Parallel& parallel = {});

/// metrics.json of an evaluation: per experiment its settings, every trial's metrics, and per
/// metric, controller and joint the mean, std, count and Welch's p against every other
/// controller (p_vs_4c_dc: against 4c-DC).
nlohmann::json EvaluationMetrics(const EvaluationResult& result);

/// report.md of an evaluation, rendered from its metrics.json alone (with the paper's claims and
/// Table III). `plots`: whether the bar charts were drawn.
std::string EvaluationReport(const nlohmann::json& metrics, const PaperClaims& paper, bool plots);

/// Writes metrics.json, the bar charts if matplotlib is available, and report.md into `out`.
/// Returns a note about the plots (empty when they were drawn).
std::string WriteEvaluationReport(const std::string& out, const EvaluationResult& result);

/// One value of a swept controller parameter.
struct SweepPoint {
  double value = 0;
  TrialMetrics metrics;
};

/// The sweep's jobs, one per value: "<parameter> = <value>".
std::vector<std::string> SweepJobNames(const std::string& parameter, const std::vector<double>& values);

/// Runs `controller` on trial 0 of magnitude `magnitude` of `experiment` for each value of
/// `parameter` ("cf" = force gain, "alpha" = acceleration scale): the values of
/// `parallel.shard`, on `parallel.workers` threads, returned in the order of `values`.
std::vector<SweepPoint> RunSweep(const ExperimentConfig& experiment, const std::string& controller,
                                 const std::string& parameter, const std::vector<double>& values, int magnitude,
                                 const std::function<void(int, int)>& progress = {}, const Parallel& parallel = {});

/// The metrics of a sweep (the entry sweeps.<parameter> of the sweep folder's metrics.json): the
/// experiment's settings, and per value stable, passive, faults, energy, Z11 per joint and, for
/// Cf, Cp / (1 - Cf) per joint from the configured position gains.
nlohmann::json SweepMetrics(const ExperimentConfig& experiment, const std::string& controller, const std::string& parameter,
                            int magnitude, const std::vector<SweepPoint>& points);

/// sweep_<parameter>.md rendered from SweepMetrics alone. `plot`: whether the plot was drawn.
std::string SweepReport(const nlohmann::json& sweep, bool plot);

/// Writes sweep_<parameter>.csv, adds the sweep to `out`/metrics.json (keeping the other
/// parameter's), and writes the plot when matplotlib is available and sweep_<parameter>.md
/// (where stability and passivity end, Z11 against Cp / (1 - Cf)). Returns the Markdown.
std::string WriteSweepReport(const std::string& out, const ExperimentConfig& experiment, const std::string& controller,
                             const std::string& parameter, const std::vector<SweepPoint>& points, int magnitude = 0);

}  // namespace s4c::scenarios
