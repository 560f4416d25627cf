#include <s4c/scenarios/identification_report.h>

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scoring.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;

namespace {

std::string F(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), fmt, v);
  return b;
}

// The one summary of scoring.h.
void MeanAndStd(const std::vector<double>& v, double* mean, double* std) {
  const MeanStd summary = Summarize(v);
  *mean = summary.mean;
  *std = summary.std;
}

}  // namespace

std::string TableOne(const std::vector<IdentificationResult>& results, bool feasible) {
  std::ostringstream t;
  t << "| joint |";
  for (const auto& r : results) t << " " << r.arm << " |";
  t << "\n|---|";
  for (size_t i = 0; i < results.size(); ++i) t << "---|";
  t << "\n";
  int dof = 0;
  for (const auto& r : results)
    if (!r.validation.empty()) dof = std::max(dof, static_cast<int>(r.validation[0].nrmse_ols.size()));
  for (int j = 0; j < dof; ++j) {
    t << "| J" << j + 1 << " |";
    for (const auto& r : results) {
      std::vector<double> v;
      for (const auto& run : r.validation) v.push_back(feasible ? run.nrmse_feasible(j) : run.nrmse_ols(j));
      double m, s;
      MeanAndStd(v, &m, &s);
      t << " " << F("%.2f", m) << " (" << F("%.2f", s) << ") |";
    }
    t << "\n";
  }
  return t.str();
}

std::string WriteIdentificationReport(const std::string& dir, const std::vector<IdentificationResult>& results,
                                      const std::vector<std::string>& parameter_files) {
  fs::create_directories(dir);
  std::string plots_note;
  std::ostringstream md;
  md << "# Inverse-dynamics identification\n\n"
     << "Each arm is excited along an optimized finite Fourier series (eq. 20), tracked by joint PID "
        "(Table II gains) plus gravity compensation from the nominal URDF model on the simulated plant, "
        "logged as a WAM logs (encoder positions, filtered velocity, commanded torque), processed offline "
        "and fit by ordinary least squares (eq. 19, QR) and by the physically feasible estimate; then "
        "validated on random trajectories of the same family.\n\n";
  md << "## Table I: validation NRMSE per joint, mean (std) % over "
     << (results.empty() ? 0 : results[0].validation.size()) << " trajectories\n\n"
     << "OLS estimate:\n\n" << TableOne(results, false) << "\n";
  if (!results.empty() && results[0].has_feasible)
    md << "Physically feasible estimate:\n\n" << TableOne(results, true) << "\n";
  md << "The paper reports 2.3-5.7 % per joint on the real arms.\n\n";

  for (size_t i = 0; i < results.size(); ++i) {
    const IdentificationResult& r = results[i];
    const auto& c = r.config;
    md << "## " << r.arm << " (" << r.robot << ")\n\n";
    md << "- Parameter file: `" << (i < parameter_files.size() ? parameter_files[i] : "") << "`\n";
    md << "- Plant: " << (c.ideal_plant ? "ideal (rigid body + viscous friction)" : "full (armature, Coulomb friction with stiction, quantization, noise)")
       << "; model terms: " << r.regressor_options.ToString() << "; " << r.base.count() << " base parameters of "
       << r.base.standard_count << " standard.\n";
    md << "- Excitation: " << c.excitation.harmonics << " harmonics, w_f = " << F("%.4f", c.excitation.w_f)
       << " rad/s, " << c.duration << " s; condition number " << F("%.1f", r.excitation.condition_number)
       << " (best random start " << F("%.1f", r.excitation.initial_condition_number) << "), "
       << r.excitation.evaluations << " evaluations in " << F("%.1f", r.excitation.seconds) << " s.\n";
    md << "- Data: " << c.processing.source << " signals, Butterworth order " << c.processing.filter_order << " at "
       << c.processing.cutoff_hz << " Hz (zero phase), trimmed " << c.processing.trim_start << " s / "
       << c.processing.trim_end << " s: " << r.excitation_samples << " samples.\n";
    md << "- OLS: " << F("%.1f", 1e3 * r.ols_seconds) << " ms, residual RMS " << F("%.3f", r.ols.residual_rms)
       << " N m; M(q) not positive definite at " << F("%.2f", 100 * r.ols_mass_matrix_not_pd_fraction)
       << " % of 10,000 random poses.\n";
    if (r.has_feasible) {
      md << "- Feasible estimate: " << F("%.2f", r.feasible.seconds) << " s, " << r.feasible.evaluations
         << " evaluations; mean square residual up by " << F("%.3g", r.feasible.data_cost_increase)
         << " N^2 m^2; smallest pseudo-inertia eigenvalue per body:";
      for (int k = 0; k < r.feasible_pseudo_inertia_min_eigenvalues.size(); ++k)
        md << " " << F("%.3g", r.feasible_pseudo_inertia_min_eigenvalues(k));
      md << "; M(q) not positive definite at " << F("%.2f", 100 * r.feasible_mass_matrix_not_pd_fraction)
         << " % of 10,000 random poses.\n";
    }
    md << "\n| base parameter | OLS | std | plant (truth) |\n|---|---|---|---|\n";
    for (int j = 0; j < r.base.count(); ++j)
      md << "| `" << r.base.names[j] << "` | " << F("%.5g", r.ols.pi_b(j)) << " | " << F("%.2g", r.ols.std_dev(j))
         << " | " << F("%.5g", r.pi_true_b(j)) << " |\n";
    md << "\nThe plant column is what the simulated arm really has (URDF rigid body plus the plant's friction); "
          "terms the model leaves out (armature, Coulomb friction) are absorbed elsewhere.\n\n";
    // Validation trajectory 1, measured versus predicted.
    if (!r.validation.empty()) {
      const ValidationRun& v = r.validation[0];
      const std::string csv = (fs::path(dir) / ("validation_" + r.arm + ".csv")).string();
      std::ofstream f(csv);
      const int n = static_cast<int>(v.nrmse_ols.size());
      f << "t";
      for (int j = 1; j <= n; ++j) f << ",tau" << j;
      for (int j = 1; j <= n; ++j) f << ",pred" << j;
      f << "\n";
      const Eigen::Index m = v.tau.size() / n;
      for (Eigen::Index s = 0; s < m; ++s) {
        f << F("%.3f", s * 0.002);
        for (int j = 0; j < n; ++j) f << "," << v.tau(s * n + j);
        for (int j = 0; j < n; ++j) f << "," << v.predicted_ols(s * n + j);
        f << "\n";
      }
      f.close();
      const std::string png = "validation_" + r.arm + ".png";
      const std::string note =
          RunPlotScript("plot_identification.py", {csv, (fs::path(dir) / png).string(), r.arm + ": validation trajectory 1"});
      if (note.empty())
        md << "![" << r.arm << " validation](" << png << ")\n\n";
      else
        plots_note = note + " (CSV written)";
      md << "Measured and predicted torques of validation trajectory 1: `validation_" << r.arm << ".csv`.\n\n";
    }
  }
  std::ofstream(fs::path(dir) / "report.md") << md.str();
  return plots_note;
}

}  // namespace s4c::scenarios
