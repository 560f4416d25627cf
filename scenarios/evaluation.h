#pragma once
// `s4c evaluate`: every controller on every trial of the scenario files, scored, compared
// (Welch's t-test against 4c-DC), and written as one results folder: per-trial CSV logs,
// metrics.json, report.md (metric tables, the paper's Table III), bar charts.

#include "scenarios/experiments.h"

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

}  // namespace s4c::scenarios
