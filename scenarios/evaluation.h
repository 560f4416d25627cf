#pragma once
// `s4c evaluate`: every controller on every trial of the scenario files, scored, compared
// (Welch's t-test against 4c-DC), and written as one results folder: per-trial CSV logs,
// metrics.json, report.md (metric tables, the paper's Table III), bar charts.

#include <s4c/scenarios/experiments.h>

#include <functional>
#include <string>
#include <vector>

namespace s4c::scenarios {

struct EvaluationResult {
  std::vector<ExperimentConfig> experiments;
  std::vector<std::vector<TrialMetrics>> trials;  ///< per experiment
  double wall_seconds = 0;
};

/// Runs the experiments; writes trial CSVs under out/trials/ when `out` is not empty.
/// `progress(done, total, label)` after each trial.
EvaluationResult RunEvaluation(const std::vector<ExperimentConfig>& experiments, const std::string& out,
                               const std::function<void(int, int, const std::string&)>& progress = {});

/// Writes metrics.json and report.md into `out`, and the bar charts if matplotlib is
/// available. Returns a note about the plots (empty when they were drawn).
std::string WriteEvaluationReport(const std::string& out, const EvaluationResult& result);

/// One value of a swept controller parameter.
struct SweepPoint {
  double value = 0;
  TrialMetrics metrics;
};

/// Runs `controller` on trial 0 of magnitude `magnitude` of `experiment` for each value of
/// `parameter` ("cf" = force gain, "alpha" = acceleration scale).
std::vector<SweepPoint> RunSweep(const ExperimentConfig& experiment, const std::string& controller,
                                 const std::string& parameter, const std::vector<double>& values, int magnitude,
                                 const std::function<void(int, int)>& progress = {});

/// Writes sweep_<parameter>.csv, sweep_<parameter>.md (where stability and passivity end, Z11
/// against Cp / (1 - Cf)) and a plot when matplotlib is available. Returns the Markdown.
std::string WriteSweepReport(const std::string& out, const ExperimentConfig& experiment, const std::string& controller,
                             const std::string& parameter, const std::vector<SweepPoint>& points);

}  // namespace s4c::scenarios
