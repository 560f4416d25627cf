#include <s4c/scenarios/evaluation.h>

#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/run/log.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/settings.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct EvaluationJob {
  int experiment, magnitude, trial;
  std::string controller;
  std::string file_stem() const { return controller + "_m" + std::to_string(magnitude) + "_t" + std::to_string(trial); }
};

std::vector<EvaluationJob> EvaluationJobs(const std::vector<ExperimentConfig>& experiments) {
  std::vector<EvaluationJob> jobs;
  for (size_t e = 0; e < experiments.size(); ++e)
    for (const auto& c : experiments[e].controllers)
      for (int m = 0; m < experiments[e].magnitudes(); ++m)
        for (int t = 0; t < experiments[e].trials; ++t) jobs.push_back({static_cast<int>(e), m, t, c});
  return jobs;
}

}  // namespace

std::vector<std::string> EvaluationJobNames(const std::vector<ExperimentConfig>& experiments) {
  std::vector<std::string> names;
  for (const EvaluationJob& j : EvaluationJobs(experiments))
    names.push_back(experiments[static_cast<size_t>(j.experiment)].name + "/" + j.file_stem());
  return names;
}

EvaluationResult RunEvaluation(const std::vector<ExperimentConfig>& experiments, const std::string& out,
                               const std::function<void(int, int, const std::string&)>& progress, const Parallel& parallel) {
  EvaluationResult r;
  r.experiments = experiments;
  const std::vector<EvaluationJob> jobs = EvaluationJobs(experiments);
  const std::vector<int> selected = ShardJobs(static_cast<int>(jobs.size()), parallel.shard);
  const auto start = std::chrono::steady_clock::now();
  for (const auto& e : experiments)
    if (!out.empty()) fs::create_directories(fs::path(out) / "trials" / e.name);
  std::vector<TrialMetrics> metrics(jobs.size());
  std::vector<std::string> frames(jobs.size());
  RunJobs(EvaluationJobNames(experiments), selected, parallel.workers, [&](int i) {
    const EvaluationJob& job = jobs[static_cast<size_t>(i)];
    const ExperimentConfig& e = experiments[static_cast<size_t>(job.experiment)];
    const fs::path dir = fs::path(out) / "trials" / e.name;
    // The first trial of each controller is rendered at its end, from the scenario's camera.
    const std::string png = !out.empty() && job.magnitude == 0 && job.trial == 0 ? (dir / (job.controller + "_end.png")).string() : "";
    if (!png.empty()) fs::remove(png);  // so that only this run's frame is reported
    const TrialLog log = RunTrial(e, job.controller, job.magnitude, job.trial, png);
    if (!png.empty() && fs::exists(png)) frames[static_cast<size_t>(i)] = fs::relative(png, out).string();
    TrialMetrics m = Score(e, log);
    m.controller = job.controller;
    m.magnitude = job.magnitude;
    m.trial = job.trial;
    if (!out.empty()) log.WriteCsv((dir / (job.file_stem() + ".csv")).string());
    metrics[static_cast<size_t>(i)] = std::move(m);
  }, progress);
  r.trials.resize(experiments.size());
  r.end_frames.resize(experiments.size());
  for (const int i : selected) {
    const EvaluationJob& job = jobs[static_cast<size_t>(i)];
    r.trials[static_cast<size_t>(job.experiment)].push_back(metrics[static_cast<size_t>(i)]);
    if (!frames[static_cast<size_t>(i)].empty()) r.end_frames[static_cast<size_t>(job.experiment)][job.controller] = frames[static_cast<size_t>(i)];
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace {

constexpr double kNewtonsPerPound = kKilogramsPerPound * 9.80665;  // pound-force, 4.44822 N

// Every metric twice where the paper's group computed it differently: the project's definition
// (docs/reports.md: range-normalized, after analysis_start, Z11 over the steady window) and the
// group's (its plotting scripts: whole log; force tracking and Table III mean-normalized). metrics.json
// labels each with its definition; claims say which one they are compared on.
struct Metric {
  const char* key;
  const char* title;
  const char* unit;
  JointVector TrialMetrics::*field;
  const char* ideal;
  const char* definition;  // project or group
};

const std::vector<Metric>& Metrics(ExperimentKind kind) {
  static const std::vector<Metric> free_motion = {
      {"tracking_nrmse", "Free-motion position tracking NRMSE(q_f, q_l)", "%", &TrialMetrics::tracking_nrmse, "0", "project"},
      {"leader_impedance", "Leader impedance RMS(tau_h_hat) / RMS(q_l - q_l(0))", "N m/rad", &TrialMetrics::leader_impedance, "0", "project"},
      {"estimation_nrmse_leader", "Leader estimation NRMSE(tau_h_hat, tau_h)", "%", &TrialMetrics::estimation_nrmse_leader, "0", "project"},
      {"group_tracking_nrmse", "Free-motion tracking, group: RMSE(q_f - q_l) / (max q_f - min q_f), whole log", "%",
       &TrialMetrics::group_tracking_nrmse, "0", "group"},
      {"group_leader_impedance", "Leader impedance, group: RMS(ext_L) / RMS(q_l - q_l[0]), whole log", "N m/rad",
       &TrialMetrics::group_leader_impedance, "0", "group"}};
  static const std::vector<Metric> hard_contact = {
      {"force_tracking_nrmse", "Hard-contact force tracking NRMSE(tau_e_hat, tau_h_hat)", "%", &TrialMetrics::force_tracking_nrmse, "0", "project"},
      {"z11", "Maximum transmittable impedance Z11 = RMS(tau_h_hat) / RMSE(q_l - q_f)", "N m/rad", &TrialMetrics::z11, "infinity", "project"},
      {"estimation_nrmse_leader", "Leader estimation NRMSE(tau_h_hat, J^T F of the weight)", "%", &TrialMetrics::estimation_nrmse_leader, "0", "project"},
      {"estimation_nrmse_follower", "Follower estimation NRMSE(tau_e_hat, tau_e)", "%", &TrialMetrics::estimation_nrmse_follower, "0", "project"},
      {"group_force_tracking_nrmse", "Force tracking, group: RMSE(ext_L + ext_F) / |mean(ext_L)|, whole log", "%",
       &TrialMetrics::group_force_tracking_nrmse, "0", "group"},
      {"group_z11", "Z11, group: RMS(ext_L) / RMSE(q_f - q_l), whole log", "N m/rad", &TrialMetrics::group_z11, "infinity", "group"},
      {"group_estimation_nrmse_leader", "Leader estimation, group: 5 Hz RC, RMSE(J^T F of the weight - estimate) / |mean(estimate)|",
       "%", &TrialMetrics::group_estimation_nrmse_leader, "0", "group"},
      {"group_estimation_nrmse_follower", "Follower estimation, group: 5 Hz RC, RMSE(tau_e - estimate) / |mean(estimate)| "
       "(the exact contact torques stand in for the scale's reading by J^T)", "%", &TrialMetrics::group_estimation_nrmse_follower, "0", "group"}};
  return kind == ExperimentKind::kFreeMotion ? free_motion : hard_contact;
}

// One metric at one joint over the trials of a controller (undefined values included: Summarize
// and WelchP leave them out).
std::vector<double> Values(const std::vector<TrialMetrics>& trials, const std::string& controller, JointVector TrialMetrics::*f,
                           int joint) {
  std::vector<double> v;
  for (const auto& t : trials)
    if (t.controller == controller && (t.*f).size() > joint) v.push_back((t.*f)(joint));
  return v;
}

std::vector<std::string> Order(const json& j) {
  std::vector<std::string> v;
  for (const auto& s : j.value("order", json::array())) v.push_back(s.get<std::string>());
  return v;
}

std::vector<std::string> Controllers(const json& experiment) {
  std::vector<std::string> v;
  for (const auto& s : experiment["settings"].value("controllers", json::array())) v.push_back(s.get<std::string>());
  return v;
}

std::string MeanStdCell(const json& summary, size_t joint) {
  return Num(JsonDouble(summary.value("mean", json()), joint)) + " (" + Num(JsonDouble(summary.value("std", json()), joint)) + ")";
}

}  // namespace

json EvaluationMetrics(const EvaluationResult& r) {
  json j;
  j["wall_seconds"] = r.wall_seconds;
  j["order"] = json::array();
  for (size_t e = 0; e < r.experiments.size(); ++e) {
    const ExperimentConfig& ex = r.experiments[e];
    const auto& trials = r.trials[e];
    j["order"].push_back(ex.name);
    json& je = j["experiments"][ex.name];
    je["file"] = ex.file;
    je["settings"] = SettingsJson(ex);
    je["end_frames"] = e < r.end_frames.size() ? json(r.end_frames[e]) : json::object();
    for (const auto& t : trials) {
      json jt = {{"controller", t.controller}, {"magnitude", t.magnitude}, {"trial", t.trial}, {"faults", t.faults}};
      for (const Metric& m : Metrics(ex.kind)) jt[m.key] = JsonArray(t.*m.field);
      if (ex.kind == ExperimentKind::kHardContact) {
        jt["scale_mean_newton"] = t.scale_mean_newton;
        jt["scale_start_newton"] = t.scale_start_newton;
        jt["scale_end_newton"] = t.scale_end_newton;
      }
      jt["stable"] = t.stable();
      jt["passive"] = Passive(t);
      jt["min_energy"] = t.min_energy;
      jt["channel"] = {{"min_energy", JsonNumber(t.channel_min_energy)},
                       {"observed_min", {JsonNumber(t.observed_min[0]), JsonNumber(t.observed_min[1])}},
                       {"dissipated", {JsonNumber(t.dissipated[0]), JsonNumber(t.dissipated[1])}},
                       {"damping_fraction", {JsonNumber(t.damping_fraction[0]), JsonNumber(t.damping_fraction[1])}}};
      jt["max_position_error"] = t.max_position_error;
      jt["saturation"] = SaturationJson(t.saturation[0].fraction, t.saturation[0].seconds, t.saturation[1].fraction,
                                        t.saturation[1].seconds);
      if (!t.fault_description.empty()) jt["fault_description"] = t.fault_description;
      jt["csv"] = "trials/" + ex.name + "/" + t.controller + "_m" + std::to_string(t.magnitude) + "_t" +
                  std::to_string(t.trial) + ".csv";
      je["trials"].push_back(jt);
    }
    for (const Metric& m : Metrics(ex.kind)) {
      je["metrics"].push_back(m.key);
      je["metric_info"][m.key] = {{"title", m.title}, {"unit", m.unit}, {"ideal", m.ideal}, {"definition", m.definition}};
      for (const auto& c : ex.controllers) {
        json& jm = je["summary"][m.key][c];
        for (int joint = 0; joint < kMaxDof; ++joint) {
          const std::vector<double> v = Values(trials, c, m.field, joint);
          if (v.empty()) break;
          const MeanStd s = Summarize(v);
          jm["mean"].push_back(JsonNumber(s.mean));
          jm["std"].push_back(JsonNumber(s.std));
          jm["n"].push_back(s.n);
          const double p_4c_dc = WelchP(v, Values(trials, "4c-DC", m.field, joint));
          jm["p_vs_4c_dc"].push_back(JsonNumber(p_4c_dc));
          for (const auto& o : ex.controllers)
            if (o != c)
              jm["p"][o].push_back(JsonNumber(o == "4c-DC" ? p_4c_dc : WelchP(v, Values(trials, o, m.field, joint))));
        }
      }
    }
  }
  return j;
}

std::string EvaluationReport(const json& j, const PaperClaims& paper, bool plots) {
  std::ostringstream md;
  md << "# Transparency evaluation\n\n"
     << "Every controller on every trial of the scenario files, rendered from `metrics.json`, scored twice: by the "
        "project's metric definitions (range-normalized, after `analysis_start`, Z11 over the steady window; titles "
        "without a tag) and by the paper's group's formulas (whole log, no window; force tracking and Table III "
        "normalized by the mean; titles tagged [group]). Cells: mean (std) over magnitudes x trials; `*` marks a "
        "difference from 4c-DC with p < 0.05 (Welch's t-test). Joints 2 and 4 are the paper's headline joints. "
        "Faulted trials are counted; their metrics describe a run whose supervisor stopped the arm.\n\n";
  std::string first_hard_contact, first_free_motion;
  for (const std::string& name : Order(j)) {
    const json& e = j["experiments"][name];
    const json& s = e["settings"];
    const std::vector<std::string> controllers = Controllers(e);
    const bool free_motion = s.value("kind", "") == "free_motion";
    if (free_motion && first_free_motion.empty()) first_free_motion = name;
    if (!free_motion && first_hard_contact.empty()) first_hard_contact = name;
    md << "## " << name << " (`" << e.value("file", "") << "`)\n\n"
       << s.value("magnitudes", 0) << " magnitudes x " << s.value("trials", 0) << " trials of "
       << Num(JsonDouble(s, "duration")) << " s per controller; Cf = " << Num(JsonDouble(s, "force_gain"))
       << ", alpha = " << Num(JsonDouble(s, "acceleration_scale")) << ", Cp: kp =";
    for (const auto& kp : s["position_gains"]["kp"]) md << " " << Num(JsonDouble(kp));
    md << " N m/rad; protocol " << s.value("protocol", "project") << ", implementation " << s.value("implementation", "paper")
       << " (ff at the " << s.value("feedforward_at", "other") << " arm's state, estimate from the "
       << s.value("estimate_from", "reported") << " torque, output low-pass " << Num(JsonDouble(s, "output_low_pass"))
       << " rad/s, gravity " << s.value("gravity", "identified")
       << "). Channel energy: what the channel (both sides' coupling terms and the link) has absorbed, summed over the "
          "joints, from the passivity observer at both ports (docs/delay.md); below zero the channel generated energy. "
          "The passivity controller dissipates only where it is on (`controller: passivity: {controller: on}`)."
       << "\n\n| controller | trials with a fault | "
       << "trials with a joint's torque saturated > " << Num(100 * kSaturationReportFraction) << " % of the trial | "
       << "channel energy, lowest [J] | passivity controller: dissipated [J], mean |\n|---|---|---|---|---|\n";
    std::string saturation_lines;
    for (const auto& c : controllers) {
      int n = 0, f = 0, saturated = 0;
      std::string worst;
      double worst_fraction = 0, lowest = std::numeric_limits<double>::quiet_NaN();
      std::vector<double> dissipated;
      for (const auto& t : e["trials"]) {
        if (t.value("controller", "") != c) continue;
        ++n, f += t.value("faults", 0) > 0;
        const json& ch = t.value("channel", json::object());
        const double low = JsonDouble(ch, "min_energy");
        if (std::isfinite(low) && !(low >= lowest)) lowest = low;
        if (ch.contains("dissipated"))
          dissipated.push_back(JsonDouble(ch["dissipated"], 0) + JsonDouble(ch["dissipated"], 1));
        const json& sat = t.value("saturation", json::object());
        if (SaturatedJoints(sat, kSaturationReportFraction).empty()) continue;
        ++saturated;
        double most = 0;
        for (const char* arm : {"leader", "follower"})
          if (sat.contains(arm))
            for (const auto& x : sat[arm]["fraction"]) most = std::max(most, JsonDouble(x));
        if (most > worst_fraction) {
          worst_fraction = most;
          worst = "magnitude " + std::to_string(t.value("magnitude", 0)) + ", trial " + std::to_string(t.value("trial", 0)) +
                  ": " + SaturatedJoints(sat, kSaturationReportFraction);
        }
      }
      md << "| " << c << " | " << f << " of " << n << " | " << saturated << " of " << n << " | " << Num(lowest, 4) << " | "
         << Num(Summarize(dissipated).mean, 4) << " |\n";
      if (!worst.empty()) saturation_lines += "- torque saturation of " + c + ", longest (" + worst + ")\n";
    }
    md << "\n";
    if (!saturation_lines.empty())
      md << "Torque at the supervisor's limit (the drive's effort limit; the law is not what runs there), share of "
            "the trial:\n\n"
         << saturation_lines << "\n";
    if (!free_motion) {
      // The scale as the group read it, at the start and at the end of each trial, per weight.
      const json weights = s.value("weights", json::array());
      const std::string unit = s.value("weight_unit", "kg");
      md << "Kitchen scale [lb] (1 lb = 4.44822 N), mean over the trials of each weight, read at the start (t = "
         << Num(JsonDouble(s, "analysis_start")) << " s) and at the end:\n\n| controller |";
      for (size_t m = 0; m < weights.size(); ++m)
        md << " " << Num(JsonDouble(weights, m)) << " " << unit << ": start | end |";
      md << "\n|---|";
      for (size_t m = 0; m < weights.size(); ++m) md << "---|---|";
      md << "\n";
      for (const auto& c : controllers) {
        md << "| " << c << " |";
        for (size_t m = 0; m < weights.size(); ++m) {
          std::vector<double> start, end;
          for (const auto& t : e["trials"])
            if (t.value("controller", "") == c && t.value("magnitude", -1) == static_cast<int>(m)) {
              start.push_back(JsonDouble(t, "scale_start_newton") / kNewtonsPerPound);
              end.push_back(JsonDouble(t, "scale_end_newton") / kNewtonsPerPound);
            }
          md << " " << Num(Summarize(start).mean) << " | " << Num(Summarize(end).mean) << " |";
        }
        md << "\n";
      }
      md << "\n";
    }
    for (const auto& c : controllers)
      for (const auto& t : e["trials"])
        if (t.value("controller", "") == c && t.contains("fault_description")) {
          md << "- first fault of " << c << " (magnitude " << t.value("magnitude", 0) << ", trial " << t.value("trial", 0)
             << "): " << t["fault_description"].get<std::string>() << "\n";
          break;
        }
    md << "\n";
    const json& frames = e.value("end_frames", json::object());
    if (!frames.empty()) {
      md << "Last frame of each controller's first trial (camera `" << s.value("camera", "") << "`):\n\n";
      for (const auto& c : controllers)
        if (frames.contains(c)) md << "![" << c << "](" << frames[c].get<std::string>() << ") ";
      md << "\n\n";
    }
    for (const auto& key_json : e.value("metrics", json::array())) {
      const std::string key = key_json.get<std::string>();
      const json& per_controller = e["summary"][key];
      const json& mi = e["metric_info"].value(key, json::object());
      md << "### " << (mi.value("definition", "") == "group" ? "[group] " : "") << mi.value("title", key) << " ["
         << mi.value("unit", "") << "], ideal " << mi.value("ideal", "")
         << "\n\n| controller | J1 | J2 | J3 | J4 |\n|---|---|---|---|---|\n";
      for (const auto& c : controllers) {
        if (!per_controller.contains(c)) continue;
        const json& sc = per_controller[c];
        md << "| " << c << " |";
        for (size_t joint = 0; joint < sc.value("mean", json::array()).size(); ++joint) {
          const double p = JsonDouble(sc.value("p_vs_4c_dc", json()), joint);
          md << " " << MeanStdCell(sc, joint) << (c != "4c-DC" && p < kSignificance ? " *" : "") << " |";
        }
        md << "\n";
      }
      md << "\n";
      if (plots && key.find("estimation") == std::string::npos) md << "![" << key << "](" << name << "_" << key << ".png)\n\n";
    }
  }
  // Table III: both arms from the first hard-contact experiment, as the paper.
  if (!first_hard_contact.empty()) {
    const json& hc = j["experiments"][first_hard_contact];
    md << "## Table III: external-torque estimation NRMSE, mean (std) %\n\n"
       << "Both arms from hard contact (`" << first_hard_contact << "`), as the paper: the leader's truth is the "
          "weight's force mapped by J^T, the follower's the exact contact torques.\n\n"
       << TableThreeMarkdown(paper, hc) << "\n"
       << "The weight is hung on over " << Num(JsonDouble(hc["settings"], "load_time"))
       << " s; the leader's error is mostly the stiction that holds part of it while the arm is still, and the "
          "follower's landing on the scale. At J1 and J3 the weight puts almost no torque, so an error normalized by "
          "the truth's range says little there.\n";
    if (!first_free_motion.empty()) {
      const json& s = j["experiments"][first_free_motion]["summary"]["estimation_nrmse_leader"].value("2c-GC", json::object());
      if (!s.empty())
        md << "In free motion (`" << first_free_motion << "`) the leader's J2 estimate of the operator's torque is off by "
           << MeanStdCell(s, 1) << " % under 2c-GC: it carries the (1 - alpha) M ddq that the model is not fed.\n";
    }
    md << "\n";
  }
  ResultsData data;
  data.evaluate = j;
  md << "## The paper's claims, checked\n\n"
     << "From `" << fs::path(paper.file).filename().string() << "`: a claim agrees only when its direction holds at "
        "every joint named and, where the paper claims p < 0.05, the sim's Welch p < 0.05 too. Transparency claims are "
        "checked on each experiment of the group's protocol, with the group's metric formulas (the claims file's "
        "defaults).\n\n"
     << ClaimsMarkdown(ClaimsJson(CheckClaims(paper, data)), {"evaluate"}, false)
     << "\nWhere the sim differs, `docs/teleoperation.md` gives the evidence and the mechanism.\n\n";
  md << "Wall time of the whole evaluation: " << Num(JsonDouble(j, "wall_seconds")) << " s.\n";
  return md.str();
}

std::string WriteEvaluationReport(const std::string& out, const EvaluationResult& r) {
  fs::create_directories(out);
  const json j = EvaluationMetrics(r);
  WriteFileAtomically((fs::path(out) / "metrics.json").string(), j.dump(1) + "\n");
  const std::string note = RunPlotScript("plot_evaluation.py", {(fs::path(out) / "metrics.json").string(), out});
  WriteFileAtomically((fs::path(out) / "report.md").string(), EvaluationReport(j, LoadPaperClaims(), note.empty()));
  return note;
}

std::vector<std::string> SweepJobNames(const std::string& parameter, const std::vector<double>& values) {
  std::vector<std::string> names;
  for (double v : values) names.push_back(parameter + " = " + FormatNumber(v));
  return names;
}

std::vector<SweepPoint> RunSweep(const ExperimentConfig& experiment, const std::string& controller,
                                 const std::string& parameter, const std::vector<double>& values, int magnitude,
                                 const std::function<void(int, int)>& progress, const Parallel& parallel) {
  if (parameter != "cf" && parameter != "alpha")
    throw ConfigError("sweep: parameter: expected cf or alpha, found '" + parameter + "'");
  if (magnitude < 0 || magnitude >= experiment.magnitudes())
    throw ConfigError("sweep: magnitude " + std::to_string(magnitude) + " outside 0.." + std::to_string(experiment.magnitudes() - 1));
  const std::vector<int> selected = ShardJobs(static_cast<int>(values.size()), parallel.shard);
  std::vector<SweepPoint> all(values.size());
  RunJobs(SweepJobNames(parameter, values), selected, parallel.workers, [&](int i) {
    ExperimentConfig e = experiment;
    if (parameter == "cf")
      SetForceGain(&e, values[static_cast<size_t>(i)]);
    else
      SetAccelerationScale(&e, values[static_cast<size_t>(i)]);
    e.Validate();
    SweepPoint& p = all[static_cast<size_t>(i)];
    p.value = values[static_cast<size_t>(i)];
    p.metrics = Score(e, RunTrial(e, controller, magnitude, 0));
    p.metrics.controller = controller;
  }, [&](int done, int total, const std::string&) { if (progress) progress(done, total); });
  std::vector<SweepPoint> points;
  for (const int i : selected) points.push_back(all[static_cast<size_t>(i)]);
  return points;
}

json SweepMetrics(const ExperimentConfig& e, const std::string& controller, const std::string& parameter, int magnitude,
                  const std::vector<SweepPoint>& points) {
  json j;
  j["scenario"] = e.file;
  j["experiment"] = e.name;
  j["controller"] = controller;
  j["parameter"] = parameter;
  j["label"] = parameter == "cf" ? "Cf" : "alpha";
  j["magnitude"] = magnitude;
  j["settings"] = SettingsJson(e);
  j["passivity_tolerance"] = kPassivityTolerance;
  j["points"] = json::array();
  const JointVector& kp = PositionGains(e).kp;
  for (const auto& p : points) {
    const TrialMetrics& m = p.metrics;
    json jp = {{"value", p.value},         {"stable", m.stable()},
               {"passive", Passive(m)},    {"faults", m.faults},
               {"min_energy", m.min_energy}, {"max_position_error", m.max_position_error},
               {"z11", JsonArray(m.z11)}};
    if (parameter == "cf") {
      // Z11 of a transparent system in hard contact: Cp / (1 - Cf), with Cp the static
      // stiffness of the configured position loop.
      JointVector expected(kp.size());
      for (int k = 0; k < kp.size(); ++k) expected(k) = p.value < 1 ? kp(k) / (1 - p.value) : std::nan("");
      jp["cp_over_one_minus_cf"] = JsonArray(expected);
    }
    j["points"].push_back(jp);
  }
  return j;
}

std::string SweepReport(const json& s, bool plot) {
  std::ostringstream md;
  const std::string label = s.value("label", "");
  const bool cf = s.value("parameter", "") == "cf";
  const double tolerance = JsonDouble(s, "passivity_tolerance");
  md << "## Sweep of " << label << ": " << s.value("controller", "") << " on " << s.value("experiment", "") << " (magnitude "
     << s.value("magnitude", 0) << ", trial 0)\n\n"
     << "Stable: no supervisor fault and |q_l - q_f| < 0.5 rad. Passive: the energy the two-port absorbed, "
        "integral(tau_h dq_l - tau_e dq_f) dt with the true torques, never drops below -"
     << Num(tolerance) << " J." << (cf ? " Cp: the configured kp at J2." : "") << "\n\n"
     << "| " << label << " | stable | passive | min energy [J] | Z11 J2 [N m/rad] |" << (cf ? " Cp/(1-Cf) J2 |" : "")
     << "\n|---|---|---|---|---|" << (cf ? "---|" : "") << "\n";
  double first_unstable = std::nan(""), first_active = std::nan("");
  for (const auto& p : s["points"]) {
    const double value = JsonDouble(p, "value");
    const bool stable = p.value("stable", false), passive = p.value("passive", false);
    if (!stable && std::isnan(first_unstable)) first_unstable = value;
    if (!passive && std::isnan(first_active)) first_active = value;
    md << "| " << Num(value) << " | " << (stable ? "yes" : "**no**") << " | " << (passive ? "yes" : "**no**") << " | "
       << Num(JsonDouble(p, "min_energy")) << " | " << Num(JsonDouble(p.value("z11", json()), 1)) << " |";
    if (cf) {
      const double expected = JsonDouble(p.value("cp_over_one_minus_cf", json()), 1);
      md << " " << (std::isfinite(expected) ? Num(expected) : "inf") << " |";
    }
    md << "\n";
  }
  md << "\nFirst unstable value: " << (std::isnan(first_unstable) ? "none in the range" : Num(first_unstable))
     << "; first non-passive value: " << (std::isnan(first_active) ? "none in the range" : Num(first_active)) << ".\n";
  if (plot) md << "\n![sweep](sweep_" << s.value("parameter", "") << ".png)\n";
  return md.str();
}

std::string WriteSweepReport(const std::string& out, const ExperimentConfig& e, const std::string& controller,
                             const std::string& parameter, const std::vector<SweepPoint>& points, int magnitude) {
  fs::create_directories(out);
  const json s = SweepMetrics(e, controller, parameter, magnitude, points);
  const std::string base = (fs::path(out) / ("sweep_" + parameter)).string();
  {
    // The plot's input, from the metrics: one row per swept value.
    const int dof = static_cast<int>(PositionGains(e).kp.size());
    Log csv;
    const int value = csv.AddScalar(parameter, "1", parameter == "cf" ? "force gain Cf" : "acceleration scale alpha");
    const int stable = csv.AddScalar("stable", "1", "1: no fault and |q_l - q_f| < 0.5 rad");
    const int faults = csv.AddScalar("faults", "1", "cycles with a fault");
    const int error = csv.AddScalar("max_position_error", "rad", "largest |q_l - q_f|");
    const int energy = csv.AddScalar("min_energy", "J", "smallest energy the two-port absorbed");
    const int z11 = csv.AddJoints("z11", "N m/rad", dof, "maximum transmittable impedance");
    const int cp = parameter == "cf" ? csv.AddJoints("cp_over_one_minus_cf", "N m/rad", dof, "Cp / (1 - Cf)") : -1;
    csv.Reserve(s["points"].size());
    for (const auto& p : s["points"]) {
      csv.NewRow();
      csv.Set(value, JsonDouble(p, "value"));
      csv.Set(stable, p.value("stable", false) ? 1.0 : 0.0);
      csv.Set(faults, p.value("faults", 0));
      csv.Set(error, JsonDouble(p, "max_position_error"));
      csv.Set(energy, JsonDouble(p, "min_energy"));
      Eigen::VectorXd v(dof), w(dof);
      for (int j = 0; j < dof; ++j) {
        v(j) = JsonDouble(p["z11"], static_cast<size_t>(j));
        if (cp >= 0) w(j) = JsonDouble(p["cp_over_one_minus_cf"], static_cast<size_t>(j));
      }
      csv.Set(z11, v);
      if (cp >= 0) csv.Set(cp, w);
    }
    WriteCsv(csv, base + ".csv");
  }
  // metrics.json of the sweep folder holds every parameter swept into it.
  const fs::path metrics_file = fs::path(out) / "metrics.json";
  json all;
  if (fs::exists(metrics_file)) {
    try {
      all = json::parse(std::ifstream(metrics_file));
    } catch (const json::exception&) {
      all = json();
    }
    if (!all.is_object() || !all.contains("sweeps")) all = json();
  }
  all["sweeps"][parameter] = s;
  WriteFileAtomically(metrics_file, all.dump(1) + "\n");
  const bool plot = RunPlotScript("plot_sweep.py", {base + ".csv", base + ".png"}).empty();
  const std::string md = SweepReport(s, plot);
  WriteFileAtomically(base + ".md", md);
  return md;
}

}  // namespace s4c::scenarios
