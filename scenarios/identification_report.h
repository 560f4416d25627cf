#pragma once
// The report of `s4c identify`: report.md (the paper's Table I, excitation, estimates,
// feasibility checks), a validation CSV and a measured-versus-predicted plot per arm.

#include <s4c/scenarios/identification.h>

#include <string>
#include <vector>

namespace s4c::scenarios {

/// The paper's Table I as Markdown: NRMSE per joint, mean (std) % over the validation
/// trajectories, one column per arm.
std::string TableOne(const std::vector<IdentificationResult>& results, bool feasible);

/// Writes report.md, validation_<arm>.csv and (if python3 with matplotlib is available)
/// validation_<arm>.png into `dir`. Returns a line to show about the plots.
std::string WriteIdentificationReport(const std::string& dir, const std::vector<IdentificationResult>& results,
                                      const std::vector<std::string>& parameter_files);

}  // namespace s4c::scenarios
