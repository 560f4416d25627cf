#pragma once
// The report of `s4c identify`: metrics.json (per arm: the run's settings, the estimates, the
// validation NRMSE per trajectory and the paper's Table I as mean (std)), report.md rendered from
// it (Table I marked against the paper's, excitation, estimates, feasibility checks), a
// validation CSV and a measured-versus-predicted plot per arm.

#include <s4c/scenarios/claims.h>
#include <s4c/scenarios/identification.h>

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace s4c::scenarios {

/// metrics.json of an identification run (one or more arms).
nlohmann::json IdentificationMetrics(const std::vector<IdentificationResult>& results,
                                     const std::vector<std::string>& parameter_files);

/// The paper's Table I as Markdown, from IdentificationMetrics: NRMSE per joint, mean (std) %
/// over the validation trajectories, one column per arm; estimate "ols" or "feasible".
std::string TableOne(const nlohmann::json& metrics, const std::string& estimate);
/// The same from the results in memory.
std::string TableOne(const std::vector<IdentificationResult>& results, bool feasible);

/// report.md rendered from IdentificationMetrics alone (with the paper's identification claims).
/// `plots`: arm -> the validation plot drawn (file name), if any.
std::string IdentificationReport(const nlohmann::json& metrics, const PaperClaims& paper,
                                 const std::map<std::string, std::string>& plots);

/// Writes metrics.json, validation_<arm>.csv, (if python3 with matplotlib is available)
/// validation_<arm>.png and report.md into `dir`. Returns a line to show about the plots.
std::string WriteIdentificationReport(const std::string& dir, const std::vector<IdentificationResult>& results,
                                      const std::vector<std::string>& parameter_files);

}  // namespace s4c::scenarios
