#include <s4c/scenarios/evaluation.h>

#include <s4c/scenarios/config.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

EvaluationResult RunEvaluation(const std::vector<ExperimentConfig>& experiments, const std::string& out,
                               const std::function<void(int, int, const std::string&)>& progress) {
  EvaluationResult r;
  r.experiments = experiments;
  int total = 0, done = 0;
  for (const auto& e : experiments) total += static_cast<int>(e.controllers.size()) * e.magnitudes() * e.trials;
  const auto start = std::chrono::steady_clock::now();
  for (const auto& e : experiments) {
    r.trials.emplace_back();
    const fs::path dir = fs::path(out) / "trials" / e.name;
    if (!out.empty()) fs::create_directories(dir);
    for (const auto& c : e.controllers)
      for (int m = 0; m < e.magnitudes(); ++m)
        for (int t = 0; t < e.trials; ++t) {
          // The first trial of each controller is rendered at its end, from the scenario's camera.
          const std::string png = !out.empty() && m == 0 && t == 0 ? (dir / (c + "_end.png")).string() : "";
          const TrialLog log = RunTrial(e, c, m, t, png);
          TrialMetrics metrics = Score(e, log);
          metrics.controller = c;
          metrics.magnitude = m;
          metrics.trial = t;
          const std::string label = e.name + "/" + c + "_m" + std::to_string(m) + "_t" + std::to_string(t);
          if (!out.empty()) log.WriteCsv((dir / (c + "_m" + std::to_string(m) + "_t" + std::to_string(t) + ".csv")).string());
          r.trials.back().push_back(metrics);
          if (progress) progress(++done, total, label);
        }
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace {

json ToJson(const JointVector& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(std::isfinite(v(i)) ? json(v(i)) : json(nullptr));
  return a;
}

struct Metric {
  const char* key;
  const char* title;
  const char* unit;
  JointVector TrialMetrics::*field;
  const char* ideal;
};

const std::vector<Metric>& Metrics(ExperimentKind kind) {
  static const std::vector<Metric> free_motion = {
      {"tracking_nrmse", "Free-motion position tracking NRMSE(q_f, q_l)", "%", &TrialMetrics::tracking_nrmse, "0"},
      {"leader_impedance", "Leader impedance RMS(tau_h_hat) / RMS(q_l - q_l(0))", "N m/rad", &TrialMetrics::leader_impedance, "0"},
      {"estimation_nrmse_leader", "Leader estimation NRMSE(tau_h_hat, tau_h)", "%", &TrialMetrics::estimation_nrmse_leader, "0"}};
  static const std::vector<Metric> hard_contact = {
      {"force_tracking_nrmse", "Hard-contact force tracking NRMSE(tau_e_hat, tau_h_hat)", "%", &TrialMetrics::force_tracking_nrmse, "0"},
      {"z11", "Maximum transmittable impedance Z11 = RMS(tau_h_hat) / RMSE(q_l - q_f)", "N m/rad", &TrialMetrics::z11, "infinity"},
      {"estimation_nrmse_leader", "Leader estimation NRMSE(tau_h_hat, J^T F of the weight)", "%", &TrialMetrics::estimation_nrmse_leader, "0"},
      {"estimation_nrmse_follower", "Follower estimation NRMSE(tau_e_hat, tau_e)", "%", &TrialMetrics::estimation_nrmse_follower, "0"}};
  return kind == ExperimentKind::kFreeMotion ? free_motion : hard_contact;
}

std::vector<double> Values(const std::vector<TrialMetrics>& trials, const std::string& controller, JointVector TrialMetrics::*f,
                           int joint) {
  std::vector<double> v;
  for (const auto& t : trials)
    if (t.controller == controller && (t.*f).size() > joint && std::isfinite((t.*f)(joint))) v.push_back((t.*f)(joint));
  return v;
}

void MeanStd(const std::vector<double>& v, double* m, double* s) {
  double a = 0;
  for (double x : v) a += x;
  *m = v.empty() ? std::nan("") : a / v.size();
  double b = 0;
  for (double x : v) b += (x - *m) * (x - *m);
  *s = v.size() > 1 ? std::sqrt(b / (v.size() - 1)) : 0.0;
}

std::string F(double v) {
  char b[32];
  if (!std::isfinite(v)) return "n/a";
  std::snprintf(b, sizeof(b), std::fabs(v) >= 100 ? "%.0f" : "%.3g", v);
  return b;
}

}  // namespace

std::string WriteEvaluationReport(const std::string& out, const EvaluationResult& r) {
  fs::create_directories(out);
  json j;
  j["wall_seconds"] = r.wall_seconds;
  std::ostringstream md;
  md << "# Transparency evaluation\n\n"
     << "Every controller on every trial of the scenario files, scored with the metric definitions of "
        "evaluation.md. Cells: mean (std) over magnitudes x trials; `*` marks a difference from 4c-DC with "
        "p < 0.05 (Welch's t-test). Joints 2 and 4 are the paper's headline joints. Faulted trials are counted; "
        "their metrics describe a run whose supervisor stopped the arm.\n\n";
  for (size_t e = 0; e < r.experiments.size(); ++e) {
    const ExperimentConfig& ex = r.experiments[e];
    const auto& trials = r.trials[e];
    json& je = j["experiments"][ex.name];
    je["file"] = ex.file;
    for (const auto& t : trials) {
      json jt = {{"controller", t.controller}, {"magnitude", t.magnitude}, {"trial", t.trial}, {"faults", t.faults}};
      for (const Metric& m : Metrics(ex.kind)) jt[m.key] = ToJson(t.*m.field);
      if (ex.kind == ExperimentKind::kHardContact) jt["scale_mean_newton"] = t.scale_mean_newton;
      je["trials"].push_back(jt);
    }
    md << "## " << ex.name << " (`" << ex.file << "`)\n\n"
       << ex.magnitudes() << " magnitudes x " << ex.trials << " trials of " << ex.duration << " s per controller; Cf = "
       << ex.bilateral.leader.force_gain << ", alpha = " << ex.bilateral.leader.estimator.acceleration_scale << ".\n\n";
    // Faults per controller.
    md << "| controller | trials with a fault |\n|---|---|\n";
    for (const auto& c : ex.controllers) {
      int n = 0, f = 0;
      for (const auto& t : trials)
        if (t.controller == c) {
          ++n;
          f += t.faults > 0;
        }
      md << "| " << c << " | " << f << " of " << n << " |\n";
    }
    md << "\n";
    for (const auto& c : ex.controllers)
      for (const auto& t : trials)
        if (t.controller == c && !t.fault_description.empty()) {
          md << "- first fault of " << c << " (magnitude " << t.magnitude << ", trial " << t.trial
             << "): " << t.fault_description << "\n";
          break;
        }
    md << "\n";
    md << "Last frame of each controller's first trial (camera `" << ex.camera << "`):\n\n";
    for (const auto& c : ex.controllers) md << "![" << c << "](trials/" << ex.name << "/" << c << "_end.png) ";
    md << "\n\n";
    for (const Metric& m : Metrics(ex.kind)) {
      md << "### " << m.title << " [" << m.unit << "], ideal " << m.ideal << "\n\n| controller | J1 | J2 | J3 | J4 |\n|---|---|---|---|---|\n";
      for (const auto& c : ex.controllers) {
        md << "| " << c << " |";
        json& jm = je["summary"][m.key][c];
        for (int joint = 0; joint < 4; ++joint) {
          const std::vector<double> v = Values(trials, c, m.field, joint);
          double mean, std;
          MeanStd(v, &mean, &std);
          const double p = c == "4c-DC" ? 1.0 : WelchP(v, Values(trials, "4c-DC", m.field, joint));
          md << " " << F(mean) << " (" << F(std) << ")" << (p < 0.05 ? " *" : "") << " |";
          jm["mean"].push_back(std::isfinite(mean) ? json(mean) : json(nullptr));
          jm["std"].push_back(std);
          jm["p_vs_4c_dc"].push_back(p);
        }
        md << "\n";
      }
      md << "\n";
      if (std::string(m.key).find("estimation") == std::string::npos)
        md << "![" << m.key << "](" << ex.name << "_" << m.key << ".png)\n\n";
    }
  }
  // The paper's Table III and its claims, where both experiments ran: Table III from the first
  // free-motion file, the free-motion claims checked on every free-motion file (the paper's Cf
  // and the sim's stable one), the hard-contact claims on the first hard-contact file.
  std::vector<size_t> free_motion;
  const ExperimentConfig* hc = nullptr;
  const std::vector<TrialMetrics>* hct = nullptr;
  for (size_t e = 0; e < r.experiments.size(); ++e) {
    if (r.experiments[e].kind == ExperimentKind::kFreeMotion) free_motion.push_back(e);
    if (r.experiments[e].kind == ExperimentKind::kHardContact && !hc) hc = &r.experiments[e], hct = &r.trials[e];
  }
  if (!free_motion.empty() && hc) {
    const ExperimentConfig* fm = &r.experiments[free_motion[0]];
    const std::vector<TrialMetrics>* fmt = &r.trials[free_motion[0]];
    auto mean = [](const std::vector<TrialMetrics>& t, const std::string& c, JointVector TrialMetrics::*f, int joint) {
      double m, s;
      MeanStd(Values(t, c, f, joint), &m, &s);
      return m;
    };
    auto cell = [&](const std::vector<TrialMetrics>& t, const std::string& c, JointVector TrialMetrics::*f, int joint) {
      double m, s;
      MeanStd(Values(t, c, f, joint), &m, &s);
      return F(m) + " (" + F(s) + ")";
    };
    md << "## Table III: external-torque estimation NRMSE, mean (std) %\n\n"
       << "Both arms from hard contact (`" << hc->name << "`), as the paper: the leader's truth is the weight's force "
          "mapped by J^T, the follower's the exact contact torques.\n\n| controller | leader J2 | leader J4 | follower J2 | "
          "follower J4 |\n|---|---|---|---|---|\n";
    for (const auto& c : hc->controllers)
      md << "| " << c << " | " << cell(*hct, c, &TrialMetrics::estimation_nrmse_leader, 1) << " | "
         << cell(*hct, c, &TrialMetrics::estimation_nrmse_leader, 3) << " | "
         << cell(*hct, c, &TrialMetrics::estimation_nrmse_follower, 1) << " | "
         << cell(*hct, c, &TrialMetrics::estimation_nrmse_follower, 3) << " |\n";
    md << "\nThe weight is hung on over " << F(hc->load_time) << " s; the leader's error is mostly the stiction that "
          "holds part of it while the arm is still, and the follower's landing on the scale. At J1 and J3 the weight "
          "puts almost no torque, so an error normalized by the truth's range says little there.\n"
       << "In free motion (`" << fm->name << "`) the leader's J2 estimate of the operator's torque is off by "
       << cell(*fmt, "2c-GC", &TrialMetrics::estimation_nrmse_leader, 1)
       << " % under 2c-GC: it carries the (1 - alpha) M ddq that the model is not fed.\n";
    md << "\nThe paper reports mostly 1-13 %.\n\n## The paper's findings, checked (joint 2)\n\n"
       << "A free-motion finding is checked on each free-motion file; `p` is Welch's test of 4c-DC against "
          "the runner-up.\n\n| finding | data | sim | agrees |\n|---|---|---|---|\n";
    auto claim = [&](const std::string& text, const std::string& data, bool ok, const std::string& numbers) {
      md << "| " << text << " | " << data << " | " << numbers << " | " << (ok ? "yes" : "**no**") << " |\n";
    };
    const auto track = &TrialMetrics::tracking_nrmse;
    const auto imp = &TrialMetrics::leader_impedance;
    const auto z11 = &TrialMetrics::z11;
    const auto force = &TrialMetrics::force_tracking_nrmse;
    auto m = [&](const std::vector<TrialMetrics>& t, const std::string& c, JointVector TrialMetrics::*f) { return mean(t, c, f, 1); };
    auto faults = [](const std::vector<TrialMetrics>& t, const std::string& c) {
      int n = 0;
      for (const auto& x : t) n += x.controller == c && x.faults > 0;
      return n;
    };
    // 4c-DC against every other controller of `t`: best (lowest, or highest with `highest`)
    // and the p-value against the runner-up.
    auto best = [&](const std::vector<TrialMetrics>& t, const std::vector<std::string>& controllers,
                    JointVector TrialMetrics::*f, bool highest) {
      const double own = m(t, "4c-DC", f);
      bool ok = faults(t, "4c-DC") == 0;
      std::string runner;
      double runner_value = std::nan("");
      for (const auto& c : controllers) {
        if (c == "4c-DC") continue;
        const double v = m(t, c, f);
        if (std::isnan(runner_value) || (highest ? v > runner_value : v < runner_value)) runner = c, runner_value = v;
        ok = ok && (highest ? own >= 0.98 * v : own < v);
      }
      const double p = runner.empty() ? 1.0 : WelchP(Values(t, "4c-DC", f, 1), Values(t, runner, f, 1));
      std::string numbers = F(own) + "; next " + runner + " " + F(runner_value) + ", p = " + F(p);
      if (faults(t, "4c-DC") > 0) numbers += "; 4c-DC faulted in " + std::to_string(faults(t, "4c-DC")) + " trials";
      return std::make_pair(ok, numbers);
    };
    for (size_t e : free_motion) {
      const auto& t = r.trials[e];
      const ExperimentConfig& x = r.experiments[e];
      const std::string data = x.name + " (Cf " + F(x.bilateral.leader.force_gain) + ")";
      claim("2c-DC tracks better than 2c-GC in free motion", data, m(t, "2c-DC", track) < m(t, "2c-GC", track),
            F(m(t, "2c-DC", track)) + " vs " + F(m(t, "2c-GC", track)) + " %");
      claim("2c-DC has lower leader impedance than 2c-GC", data, m(t, "2c-DC", imp) < m(t, "2c-GC", imp),
            F(m(t, "2c-DC", imp)) + " vs " + F(m(t, "2c-GC", imp)) + " N m/rad");
      claim("4c-GC tracks better than 2c-GC in free motion", data, m(t, "4c-GC", track) < m(t, "2c-GC", track),
            F(m(t, "4c-GC", track)) + " vs " + F(m(t, "2c-GC", track)) + " %");
      const auto bt = best(t, x.controllers, track, false);
      claim("4c-DC tracks best in free motion", data, bt.first, bt.second + " (%)");
      const auto bi = best(t, x.controllers, imp, false);
      claim("4c-DC has the lowest leader impedance", data, bi.first, bi.second + " (N m/rad)");
      claim("FF lowers the leader impedance", data, m(t, "2c-GC-FF", imp) < m(t, "2c-GC", imp),
            F(m(t, "2c-GC-FF", imp)) + " vs " + F(m(t, "2c-GC", imp)));
      claim("LFB lowers the leader impedance", data, m(t, "2c-GC-LFB", imp) < m(t, "2c-GC", imp),
            F(m(t, "2c-GC-LFB", imp)) + " vs " + F(m(t, "2c-GC", imp)));
    }
    const std::string data = hc->name + " (Cf " + F(hc->bilateral.leader.force_gain) + ")";
    claim("4c-GC has a much higher Z11 than 2c-GC", data, m(*hct, "4c-GC", z11) > 1.5 * m(*hct, "2c-GC", z11),
          F(m(*hct, "4c-GC", z11)) + " vs " + F(m(*hct, "2c-GC", z11)) + " N m/rad");
    claim("force feedback roughly doubles Z11 (Cp / (1 - Cf))", data,
          std::fabs(m(*hct, "4c-GC", z11) / m(*hct, "2c-GC", z11) - 1.0 / (1.0 - hc->bilateral.leader.force_gain)) < 0.25,
          "ratio " + F(m(*hct, "4c-GC", z11) / m(*hct, "2c-GC", z11)) + ", Cp / (1 - Cf) gives " + F(1.0 / (1.0 - hc->bilateral.leader.force_gain)));
    const auto bz = best(*hct, hc->controllers, z11, true);
    claim("4c-DC has the highest Z11", data, bz.first, bz.second + " (N m/rad)");
    claim("FF degrades Z11 and force tracking in hard contact", data,
          m(*hct, "2c-GC-FF", z11) < m(*hct, "2c-GC", z11) && m(*hct, "2c-GC-FF", force) > m(*hct, "2c-GC", force),
          "Z11 " + F(m(*hct, "2c-GC-FF", z11)) + ", force " + F(m(*hct, "2c-GC-FF", force)) + " %");
    md << "\nWhere the sim differs, `docs/teleoperation.md` gives the evidence and the mechanism.\n\n";
  }
  md << "Wall time of the whole evaluation: " << F(r.wall_seconds) << " s.\n";
  std::ofstream(fs::path(out) / "metrics.json") << j.dump(1) << "\n";
  std::ofstream(fs::path(out) / "report.md") << md.str();
  return RunPlotScript("plot_evaluation.py", {(fs::path(out) / "metrics.json").string(), out});
}

std::vector<SweepPoint> RunSweep(const ExperimentConfig& experiment, const std::string& controller,
                                 const std::string& parameter, const std::vector<double>& values, int magnitude,
                                 const std::function<void(int, int)>& progress) {
  if (parameter != "cf" && parameter != "alpha")
    throw ConfigError("sweep: parameter: expected cf or alpha, found '" + parameter + "'");
  if (magnitude < 0 || magnitude >= experiment.magnitudes())
    throw ConfigError("sweep: magnitude " + std::to_string(magnitude) + " outside 0.." + std::to_string(experiment.magnitudes() - 1));
  std::vector<SweepPoint> points;
  for (size_t i = 0; i < values.size(); ++i) {
    ExperimentConfig e = experiment;
    for (ArmSideConfig* side : {&e.bilateral.leader, &e.bilateral.follower})
      (parameter == "cf" ? side->force_gain : side->estimator.acceleration_scale) = values[i];
    e.Validate();
    SweepPoint p;
    p.value = values[i];
    p.metrics = Score(e, RunTrial(e, controller, magnitude, 0));
    p.metrics.controller = controller;
    points.push_back(p);
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(values.size()));
  }
  return points;
}

std::string WriteSweepReport(const std::string& out, const ExperimentConfig& e, const std::string& controller,
                             const std::string& parameter, const std::vector<SweepPoint>& points) {
  fs::create_directories(out);
  const std::string base = (fs::path(out) / ("sweep_" + parameter)).string();
  {
    std::ofstream csv(base + ".csv");
    csv << parameter << ",stable,faults,max_position_error_rad,min_energy_J";
    for (int j = 1; j <= 4; ++j) csv << ",z11_" << j;
    csv << "\n";
    for (const auto& p : points) {
      const auto& m = p.metrics;
      csv << p.value << "," << m.stable() << "," << m.faults << "," << m.max_position_error << "," << m.min_energy;
      for (int j = 0; j < 4; ++j) csv << "," << (m.z11.size() > j ? m.z11(j) : std::nan(""));
      csv << "\n";
    }
  }
  std::ostringstream md;
  const char* label = parameter == "cf" ? "Cf" : "alpha";
  md << "## Sweep of " << label << ": " << controller << " on " << e.name << " (magnitude 0, trial 0)\n\n"
     << "Stable: no supervisor fault and |q_l - q_f| < 0.5 rad. Passive: the energy the two-port absorbed, "
        "integral(tau_h dq_l - tau_e dq_f) dt with the true torques, never drops below -0.05 J.\n\n"
     << "| " << label << " | stable | passive | min energy [J] | Z11 J2 [N m/rad] |"
     << (parameter == "cf" ? " Cp/(1-Cf) |" : "") << "\n|---|---|---|---|---|" << (parameter == "cf" ? "---|" : "") << "\n";
  double first_unstable = std::nan(""), first_active = std::nan("");
  for (const auto& p : points) {
    const auto& m = p.metrics;
    const bool passive = m.min_energy > -0.05;
    if (!m.stable() && std::isnan(first_unstable)) first_unstable = p.value;
    if (!passive && std::isnan(first_active)) first_active = p.value;
    md << "| " << F(p.value) << " | " << (m.stable() ? "yes" : "**no**") << " | " << (passive ? "yes" : "**no**") << " | "
       << F(m.min_energy) << " | " << (m.z11.size() > 1 ? F(m.z11(1)) : "n/a") << " |";
    if (parameter == "cf") md << " " << (p.value < 1 ? F(1000.0 / (1 - p.value)) : "inf") << " |";
    md << "\n";
  }
  md << "\nFirst unstable value: " << (std::isnan(first_unstable) ? "none in the range" : F(first_unstable))
     << "; first non-passive value: " << (std::isnan(first_active) ? "none in the range" : F(first_active)) << ".\n";
  if (RunPlotScript("plot_sweep.py", {base + ".csv", base + ".png"}).empty())
    md << "\n![sweep](" << fs::path(base).filename().string() << ".png)\n";
  std::ofstream(base + ".md") << md.str();
  return md.str();
}

}  // namespace s4c::scenarios
