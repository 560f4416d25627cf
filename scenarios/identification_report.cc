#include <s4c/scenarios/identification_report.h>

#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/run/log.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/scoring.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Table I of one estimate: per joint, mean and std over the validation trajectories.
json TableOneJson(const IdentificationResult& r, bool feasible) {
  json t = {{"mean", json::array()}, {"std", json::array()}};
  const int dof = r.validation.empty() ? 0 : static_cast<int>(r.validation[0].nrmse_ols.size());
  for (int j = 0; j < dof; ++j) {
    std::vector<double> v;
    for (const auto& run : r.validation) v.push_back(feasible ? run.nrmse_feasible(j) : run.nrmse_ols(j));
    const MeanStd s = Summarize(v);
    t["mean"].push_back(JsonNumber(s.mean));
    t["std"].push_back(JsonNumber(s.std));
  }
  return t;
}

std::vector<std::string> Arms(const json& j) {
  std::vector<std::string> v;
  for (const auto& a : j.value("arm_order", json::array())) v.push_back(a.get<std::string>());
  return v;
}

}  // namespace

json IdentificationMetrics(const std::vector<IdentificationResult>& results, const std::vector<std::string>& files) {
  json j;
  j["arm_order"] = json::array();
  j["terms"] = results.empty() ? "" : results[0].regressor_options.ToString();
  j["validation_trajectories"] = results.empty() ? 0 : static_cast<int>(results[0].validation.size());
  j["has_feasible"] = !results.empty() && results[0].has_feasible;
  for (size_t i = 0; i < results.size(); ++i) {
    const IdentificationResult& r = results[i];
    const auto& c = r.config;
    j["arm_order"].push_back(r.arm);
    json& a = j["arms"][r.arm];
    a["robot"] = r.robot;
    a["parameter_file"] = i < files.size() ? files[i] : "";
    a["ideal_plant"] = c.ideal_plant;
    a["terms"] = r.regressor_options.ToString();
    a["base_count"] = r.base.count();
    a["standard_count"] = r.base.standard_count;
    a["excitation"] = {{"harmonics", c.excitation.harmonics},
                       {"w_f", c.excitation.w_f},
                       {"duration", c.duration},
                       {"condition_number", r.excitation.condition_number},
                       {"initial_condition_number", r.excitation.initial_condition_number},
                       {"evaluations", r.excitation.evaluations},
                       {"seconds", r.excitation.seconds}};
    a["processing"] = {{"source", c.processing.source},
                       {"filter_order", c.processing.filter_order},
                       {"cutoff_hz", c.processing.cutoff_hz},
                       {"trim_start", c.processing.trim_start},
                       {"trim_end", c.processing.trim_end}};
    a["samples"] = r.excitation_samples;
    a["ols"] = {{"seconds", r.ols_seconds},
                {"residual_rms", r.ols.residual_rms},
                {"mass_matrix_not_pd_fraction", r.ols_mass_matrix_not_pd_fraction}};
    if (r.has_feasible) {
      a["feasible"] = {{"seconds", r.feasible.seconds},
                       {"evaluations", r.feasible.evaluations},
                       {"data_cost_increase", r.feasible.data_cost_increase},
                       {"pseudo_inertia_min_eigenvalues", JsonArray(r.feasible_pseudo_inertia_min_eigenvalues)},
                       {"mass_matrix_not_pd_fraction", r.feasible_mass_matrix_not_pd_fraction}};
    }
    a["base_parameters"] = json::array();
    for (int k = 0; k < r.base.count(); ++k)
      a["base_parameters"].push_back({{"name", r.base.names[k]},
                                      {"ols", JsonNumber(r.ols.pi_b(k))},
                                      {"std", JsonNumber(r.ols.std_dev(k))},
                                      {"plant", JsonNumber(r.pi_true_b(k))}});
    a["validation"] = {{"nrmse_ols", json::array()}, {"nrmse_feasible", json::array()}};
    for (const auto& v : r.validation) {
      a["validation"]["nrmse_ols"].push_back(JsonArray(v.nrmse_ols));
      if (r.has_feasible) a["validation"]["nrmse_feasible"].push_back(JsonArray(v.nrmse_feasible));
    }
    a["table1"]["ols"] = TableOneJson(r, false);
    if (r.has_feasible) a["table1"]["feasible"] = TableOneJson(r, true);
    if (!r.validation.empty()) a["validation_csv"] = "validation_" + r.arm + ".csv";
  }
  return j;
}

std::string TableOne(const json& j, const std::string& estimate) {
  const std::vector<std::string> arms = Arms(j);
  std::ostringstream t;
  t << "| joint |";
  for (const auto& a : arms) t << " " << a << " |";
  t << "\n|---|";
  for (size_t i = 0; i < arms.size(); ++i) t << "---|";
  t << "\n";
  size_t dof = 0;
  for (const auto& a : arms) dof = std::max(dof, j["arms"][a]["table1"].value(estimate, json::object()).value("mean", json::array()).size());
  for (size_t k = 0; k < dof; ++k) {
    t << "| J" << k + 1 << " |";
    for (const auto& a : arms) {
      const json& c = j["arms"][a]["table1"].value(estimate, json::object());
      t << " " << Num(JsonDouble(c.value("mean", json()), k), 2, 'f') << " (" << Num(JsonDouble(c.value("std", json()), k), 2, 'f')
        << ") |";
    }
    t << "\n";
  }
  return t.str();
}

std::string TableOne(const std::vector<IdentificationResult>& results, bool feasible) {
  return TableOne(IdentificationMetrics(results, {}), feasible ? "feasible" : "ols");
}

std::string IdentificationReport(const json& j, const PaperClaims& paper, const std::map<std::string, std::string>& plots) {
  std::ostringstream md;
  md << "# Inverse-dynamics identification\n\n"
     << "Each arm is excited along an optimized finite Fourier series (eq. 20), tracked by joint PID "
        "(Table II gains) plus gravity compensation from the nominal URDF model on the simulated plant, "
        "logged as a WAM logs (encoder positions, filtered velocity, commanded torque), processed offline "
        "and fit by ordinary least squares (eq. 19, QR) and by the physically feasible estimate; then "
        "validated on random trajectories of the same family. Rendered from `metrics.json`.\n\n";
  md << "## Table I: validation NRMSE per joint, mean (std) % over " << j.value("validation_trajectories", 0)
     << " trajectories\n\nEach arm's column is followed by the paper's, marked within (the paper's mean +- its std), "
        "above or below.\n\nOLS estimate:\n\n"
     << TableOneMarkdown(paper, j, "ols") << "\n";
  if (j.value("has_feasible", false))
    md << "Physically feasible estimate (the paper's, after Sousa and Cortesao):\n\n" << TableOneMarkdown(paper, j, "feasible") << "\n";
  ResultsData data;
  (j.value("terms", "") == "viscous" ? data.identify : data.identify_coulomb) = j;
  md << "### The paper's claims, checked\n\n" << ClaimsMarkdown(ClaimsJson(CheckClaims(paper, data)), {"identify"}, false) << "\n";

  for (const std::string& arm : Arms(j)) {
    const json& a = j["arms"][arm];
    const json& ex = a["excitation"];
    const json& pr = a["processing"];
    md << "## " << arm << " (" << a.value("robot", "") << ")\n\n";
    md << "- Parameter file: `" << a.value("parameter_file", "") << "`\n";
    md << "- Plant: "
       << (a.value("ideal_plant", false) ? "ideal (rigid body + viscous friction)"
                                         : "full (armature, Coulomb friction with stiction, quantization, noise)")
       << "; model terms: " << a.value("terms", "") << "; " << a.value("base_count", 0) << " base parameters of "
       << a.value("standard_count", 0) << " standard.\n";
    md << "- Excitation: " << ex.value("harmonics", 0) << " harmonics, w_f = " << Num(JsonDouble(ex, "w_f"), 4, 'f') << " rad/s, "
       << Num(JsonDouble(ex, "duration")) << " s; condition number " << Num(JsonDouble(ex, "condition_number"), 1, 'f')
       << " (best random start " << Num(JsonDouble(ex, "initial_condition_number"), 1, 'f') << "), "
       << ex.value("evaluations", 0) << " evaluations in " << Num(JsonDouble(ex, "seconds"), 1, 'f') << " s.\n";
    md << "- Data: " << pr.value("source", "") << " signals, Butterworth order " << pr.value("filter_order", 0) << " at "
       << Num(JsonDouble(pr, "cutoff_hz")) << " Hz (zero phase), trimmed " << Num(JsonDouble(pr, "trim_start")) << " s / "
       << Num(JsonDouble(pr, "trim_end")) << " s: " << a.value("samples", 0) << " samples.\n";
    const json& ols = a["ols"];
    md << "- OLS: " << Num(1e3 * JsonDouble(ols, "seconds"), 1, 'f') << " ms, residual RMS "
       << Num(JsonDouble(ols, "residual_rms"), 3, 'f') << " N m; M(q) not positive definite at "
       << Num(100 * JsonDouble(ols, "mass_matrix_not_pd_fraction"), 2, 'f') << " % of 10,000 random poses.\n";
    if (a.contains("feasible")) {
      const json& f = a["feasible"];
      md << "- Feasible estimate: " << Num(JsonDouble(f, "seconds"), 2, 'f') << " s, " << f.value("evaluations", 0)
         << " evaluations; mean square residual up by " << Num(JsonDouble(f, "data_cost_increase"))
         << " N^2 m^2; smallest pseudo-inertia eigenvalue per body:";
      for (const auto& e : f["pseudo_inertia_min_eigenvalues"]) md << " " << Num(JsonDouble(e));
      md << "; M(q) not positive definite at " << Num(100 * JsonDouble(f, "mass_matrix_not_pd_fraction"), 2, 'f')
         << " % of 10,000 random poses.\n";
    }
    md << "\n| base parameter | OLS | std | plant (truth) |\n|---|---|---|---|\n";
    for (const auto& p : a["base_parameters"])
      md << "| `" << p.value("name", "") << "` | " << Num(JsonDouble(p, "ols"), 5) << " | " << Num(JsonDouble(p, "std"), 2)
         << " | " << Num(JsonDouble(p, "plant"), 5) << " |\n";
    md << "\nThe plant column is what the simulated arm really has (URDF rigid body plus the plant's friction); "
          "terms the model leaves out (armature, Coulomb friction) are absorbed elsewhere.\n\n";
    const auto plot = plots.find(arm);
    if (plot != plots.end()) md << "![" << arm << " validation](" << plot->second << ")\n\n";
    if (a.contains("validation_csv"))
      md << "Measured and predicted torques of validation trajectory 1: `" << a["validation_csv"].get<std::string>() << "`.\n\n";
  }
  return md.str();
}

std::string WriteIdentificationReport(const std::string& dir, const std::vector<IdentificationResult>& results,
                                      const std::vector<std::string>& parameter_files) {
  fs::create_directories(dir);
  const json j = IdentificationMetrics(results, parameter_files);
  WriteFileAtomically((fs::path(dir) / "metrics.json").string(), j.dump(1) + "\n");
  std::string plots_note;
  std::map<std::string, std::string> plots;
  for (const IdentificationResult& r : results) {
    if (r.validation.empty()) continue;
    // Validation trajectory 1, measured versus predicted: the data of the plot.
    const ValidationRun& v = r.validation[0];
    const std::string csv = (fs::path(dir) / ("validation_" + r.arm + ".csv")).string();
    const int n = static_cast<int>(v.nrmse_ols.size());
    const Eigen::Index m = v.tau.size() / n;
    Log log;
    const int t = log.AddScalar("t", "s", "time after trimming");
    const int tau = log.AddJoints("tau", "N m", n, "measured torque (processed)");
    const int pred = log.AddJoints("predicted", "N m", n, "the OLS model's prediction Y_b pi_b");
    log.Reserve(static_cast<std::size_t>(m));
    for (Eigen::Index s = 0; s < m; ++s) {
      log.NewRow();
      log.Set(t, s * 0.002);
      log.Set(tau, v.tau.segment(s * n, n));
      log.Set(pred, v.predicted_ols.segment(s * n, n));
    }
    WriteCsv(log, csv);
    const std::string png = "validation_" + r.arm + ".png";
    const std::string note =
        RunPlotScript("plot_identification.py", {csv, (fs::path(dir) / png).string(), r.arm + ": validation trajectory 1"});
    if (note.empty())
      plots[r.arm] = png;
    else
      plots_note = note + " (CSV written)";
  }
  WriteFileAtomically((fs::path(dir) / "report.md").string(), IdentificationReport(j, LoadPaperClaims(), plots));
  return plots_note;
}

}  // namespace s4c::scenarios
