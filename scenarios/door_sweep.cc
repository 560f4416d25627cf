// The operator sweep: how the hand's stiffness, damping and mass move each controller's
// stability margin in the door task.

#include <s4c/controller/io/atomic_file.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/settings.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

DoorSweepConfig DoorSweepConfig::Quick() {
  DoorSweepConfig q;
  q.stiffness = {300.0, 1000.0};
  q.damping = {5.0, 50.0};
  q.mass = {0.0, 2.0};
  q.gains = {0.0, 0.5, 1.0};
  q.controllers = {"2c-GC", "4c-DC"};
  q.duration = 3.0;
  return q;
}

bool DoorRunStable(const DoorLog& log, double* max_separation) {
  const Eigen::MatrixXd q_l = log.log.Values("q_l"), q_f = log.log.Values("q_f");
  double worst = 0;
  for (Eigen::Index k = 0; k < q_l.rows(); ++k) {
    const double e = (q_l.row(k) - q_f.row(k)).cwiseAbs().maxCoeff();
    worst = std::isfinite(e) ? std::max(worst, e) : 1e9;
  }
  if (max_separation) *max_separation = worst;
  return log.faults == 0 && worst < kDoorSeparationLimit;
}

namespace {

// The force-feedback gain a controller has, and where it sits in the configuration.
const char* GainName(const std::string& controller) {
  switch (ParseArchitecture(controller)) {
    case Architecture::k4cGC:
    case Architecture::k4cDC:
      return "Cf";
    case Architecture::k2cGCFF:
    case Architecture::k2cGCLFB:
      return "K";
    default:
      return "";
  }
}
double GainOf(const ExperimentConfig& e, const std::string& name) {
  return name == "Cf" ? ForceGain(e) : AssistGain(e);
}
void SetGain(ExperimentConfig* e, const std::string& name, double g) {
  if (name == "Cf") SetForceGain(e, g);
  else e->bilateral.leader.assist_gain = e->bilateral.follower.assist_gain = g;
}

}  // namespace

namespace {

struct DoorSweepJob {
  double stiffness, damping, mass;
  std::string controller;
};

std::vector<DoorSweepJob> DoorSweepJobs(const DoorStudyConfig& config) {
  const DoorSweepConfig& s = config.sweep;
  const std::vector<std::string> controllers = s.controllers.empty() ? config.settings.controllers : s.controllers;
  std::vector<DoorSweepJob> jobs;
  for (double m : s.mass)
    for (double d : s.damping)
      for (double k : s.stiffness)
        for (const auto& controller : controllers) jobs.push_back({k, d, m, controller});
  return jobs;
}

}  // namespace

std::vector<std::string> DoorSweepJobNames(const DoorStudyConfig& config) {
  std::vector<std::string> names;
  for (const DoorSweepJob& j : DoorSweepJobs(config)) {
    char label[160];
    std::snprintf(label, sizeof(label), "%s, K = %g N/m, D = %g N s/m, m = %g kg", j.controller.c_str(), j.stiffness,
                  j.damping, j.mass);
    names.push_back(label);
  }
  return names;
}

DoorSweepResult RunDoorSweep(const DoorStudyConfig& config, const std::function<void(int, int, const std::string&)>& progress,
                             const Parallel& parallel) {
  const auto start = std::chrono::steady_clock::now();
  DoorSweepResult r;
  r.sweep = config.sweep;
  const DoorSweepConfig& s = config.sweep;
  const std::vector<DoorSweepJob> jobs = DoorSweepJobs(config);
  const std::vector<int> selected = ShardJobs(static_cast<int>(jobs.size()), parallel.shard);
  std::vector<DoorSweepCell> cells(jobs.size());
  RunJobs(DoorSweepJobNames(config), selected, parallel.workers, [&](int i) {
    const DoorSweepJob& job = jobs[static_cast<size_t>(i)];
    DoorStudyConfig c = config;
    c.hand.stiffness = job.stiffness;
    c.hand.damping = job.damping;
    c.hand.mass = job.mass;
    if (s.duration > 0) c.duration = s.duration;
    DoorSweepCell& cell = cells[static_cast<size_t>(i)];
    cell.stiffness = job.stiffness, cell.damping = job.damping, cell.mass = job.mass, cell.controller = job.controller;
    cell.gain_name = GainName(job.controller);
    auto run = [&](double gain) {
      DoorStudyConfig rc = c;
      if (!cell.gain_name.empty()) SetGain(&rc.settings, cell.gain_name, gain);
      const DoorLog log = RunDoorTrial(rc, job.controller, {}, {}, /*stop_when_unstable=*/true);
      DoorSweepRun out;
      out.gain = cell.gain_name.empty() ? NAN : gain;
      out.stable = DoorRunStable(log, &out.max_separation);
      out.faults = log.faults;
      out.end_time = log.end_time();
      out.fault = log.fault_description.substr(0, log.fault_description.find(';'));
      cell.runs.push_back(out);
      return out.stable;
    };
    if (cell.gain_name.empty()) {
      cell.nominal_stable = run(NAN);
    } else {
      cell.nominal_gain = GainOf(c.settings, cell.gain_name);
      std::vector<double> grid = s.gains;
      grid.push_back(cell.nominal_gain);
      std::sort(grid.begin(), grid.end());
      grid.erase(std::unique(grid.begin(), grid.end(), [](double a, double b) { return std::fabs(a - b) < 1e-9; }),
                 grid.end());
      // Largest stable index: lo is known stable (or -1), hi known unstable (or past the end).
      int lo = -1, hi = static_cast<int>(grid.size());
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        (run(grid[mid]) ? lo : hi) = mid;
      }
      cell.margin = lo >= 0 ? grid[lo] : NAN;
      cell.margin_is_top = lo == static_cast<int>(grid.size()) - 1;
      cell.nominal_stable = lo >= 0 && cell.nominal_gain <= grid[lo] + 1e-9;
    }
  }, progress);
  for (const int i : selected) {
    r.runs += static_cast<int>(cells[static_cast<size_t>(i)].runs.size());
    r.cells.push_back(std::move(cells[static_cast<size_t>(i)]));
  }
  if (progress) progress(static_cast<int>(selected.size()), static_cast<int>(selected.size()), "done");
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

json DoorSweepMetrics(const DoorStudyConfig& c, const DoorSweepResult& r) {
  json j;
  j["file"] = c.file;
  j["wall_seconds"] = r.wall_seconds;
  j["runs"] = r.runs;
  j["duration"] = r.sweep.duration > 0 ? r.sweep.duration : c.duration;
  j["settings"] = SettingsJson(c.settings);
  j["settings"].erase("kind");
  j["grid"] = {{"stiffness", r.sweep.stiffness}, {"damping", r.sweep.damping}, {"mass", r.sweep.mass},
               {"gains", r.sweep.gains}};
  j["hand"] = {{"weight_supported", c.hand.weight_supported},
               {"rotational_stiffness", c.hand.rotational_stiffness},
               {"rotational_damping", c.hand.rotational_damping}};
  j["separation_limit"] = kDoorSeparationLimit;
  std::vector<std::string> controllers;
  for (const auto& cell : r.cells)
    if (std::find(controllers.begin(), controllers.end(), cell.controller) == controllers.end())
      controllers.push_back(cell.controller);
  j["controllers"] = controllers;
  j["cells"] = json::array();
  for (const auto& cell : r.cells) {
    json jc = {{"controller", cell.controller}, {"stiffness", cell.stiffness}, {"damping", cell.damping},
               {"mass", cell.mass},             {"gain_name", cell.gain_name},  {"nominal_gain", JsonNumber(cell.nominal_gain)},
               {"margin", JsonNumber(cell.margin)}, {"margin_is_top", cell.margin_is_top},
               {"nominal_stable", cell.nominal_stable}, {"runs", json::array()}};
    for (const auto& run : cell.runs)
      jc["runs"].push_back({{"gain", JsonNumber(run.gain)}, {"stable", run.stable}, {"faults", run.faults},
                            {"max_separation", run.max_separation}, {"end_time", run.end_time},
                            {"fault", run.fault}});
    j["cells"].push_back(jc);
  }
  return j;
}

namespace {

std::string MarginCell(const json& cell) {
  if (cell.value("gain_name", "").empty()) return cell.value("nominal_stable", false) ? "stable" : "**unstable**";
  const double margin = JsonDouble(cell, "margin");
  std::string text = std::isnan(margin) ? "none" : (cell.value("margin_is_top", false) ? ">= " : "") + Num(margin);
  return cell.value("nominal_stable", false) ? text : "**" + text + "**";
}

}  // namespace

std::string DoorSweepReport(const json& j, bool plot) {
  const json& grid = j["grid"];
  std::ostringstream md;
  md << "# Door operator sweep\n\n"
     << "The door task of `" << j.value("file", "") << "` under each controller, for every hand of the grid: arm "
     << "endpoint stiffness K, damping D and hand mass m (the hand's weight "
     << (j["hand"].value("weight_supported", true) ? "held up by the operator" : "resting on the tool")
     << ", wrist " << Num(JsonDouble(j["hand"], "rotational_stiffness")) << " N m/rad, "
     << Num(JsonDouble(j["hand"], "rotational_damping")) << " N m s/rad). " << Num(JsonDouble(j, "duration"))
     << " s per run, " << j.value("runs", 0) << " runs in " << Num(JsonDouble(j, "wall_seconds"))
     << " s. Rendered from `metrics.json`.\n\n"
     << "**Stability margin**: for a controller with a force channel, the largest force-feedback gain (Cf of 4c-GC "
        "and 4c-DC on both sides, K of 2c-GC-FF and 2c-GC-LFB) at which the door run is stable: no supervisor fault "
        "and no joint of the leader more than "
     << Num(JsonDouble(j, "separation_limit")) << " rad from the follower's. Searched by bisection over the gains "
     << "[";
  for (size_t i = 0; i < grid["gains"].size(); ++i) md << (i ? ", " : "") << Num(grid["gains"][i].get<double>());
  md << "] plus the file's own gain, assuming a stable gain has only stable gains below it. A value below the "
        "file's gain (Cf = "
     << Num(JsonDouble(j["settings"], "force_gain")) << ", K = " << Num(JsonDouble(j["settings"], "assist_gain"))
     << ") is **bold**: that controller is unstable with that hand as configured. `>=`: stable at the largest gain "
        "searched. `none`: unstable even at gain 0. Two-channel controllers have no force gain: their cell says whether "
        "the run at the file's settings is stable. A reader picks a gain at or below the margin of the softest, "
        "least damped hand expected.\n\n";
  if (plot) md << "![margins](door_sweep.png)\n\n";
  // What ended the unstable runs, without the time: the mode that limits the gain.
  std::map<std::string, int> ended;
  int separated = 0;
  for (const auto& cell : j["cells"])
    for (const auto& run : cell["runs"]) {
      if (run.value("stable", false)) continue;
      const std::string f = run.value("fault", "");
      if (f.empty()) ++separated;
      else ++ended[cell.value("controller", "") + ": " + f.substr(0, f.find(", t ="))];
    }
  if (!ended.empty() || separated) {
    md << "Unstable runs ended by:";
    for (const auto& [what, n] : ended) md << " " << what << " (" << n << ");";
    if (separated) md << " separation without a fault (" << separated << ");";
    md << " each run stops at its first fault.\n\n";
  }
  for (const auto& controller : j["controllers"]) {
    const std::string name = controller.get<std::string>();
    md << "## " << name << "\n\n";
    for (const auto& m : grid["mass"]) {
      md << "m = " << Num(m.get<double>()) << " kg\n\n| D [N s/m] \\ K [N/m] |";
      for (const auto& k : grid["stiffness"]) md << " " << Num(k.get<double>()) << " |";
      md << "\n|---|";
      for (size_t i = 0; i < grid["stiffness"].size(); ++i) md << "---|";
      md << "\n";
      for (const auto& d : grid["damping"]) {
        md << "| " << Num(d.get<double>()) << " |";
        for (const auto& k : grid["stiffness"])
          for (const auto& cell : j["cells"])
            if (cell["controller"] == name && cell["mass"] == m && cell["damping"] == d && cell["stiffness"] == k)
              md << " " << MarginCell(cell) << " |";
        md << "\n";
      }
      md << "\n";
    }
  }
  return md.str();
}

std::string WriteDoorSweepReport(const std::string& out, const DoorStudyConfig& c, const DoorSweepResult& r) {
  fs::create_directories(out);
  const json j = DoorSweepMetrics(c, r);
  WriteFileAtomically((fs::path(out) / "metrics.json").string(), j.dump(1) + "\n");
  for (const auto& controller : j["controllers"]) {
    const std::string name = controller.get<std::string>();
    Log csv;
    const int k = csv.AddScalar("stiffness", "N/m", "operator arm endpoint stiffness K");
    const int d = csv.AddScalar("damping", "N s/m", "operator arm endpoint damping D");
    const int m = csv.AddScalar("mass", "kg", "hand mass");
    const int margin = csv.AddScalar("margin", "1", "largest stable force-feedback gain (empty: none, or no gain)");
    const int top = csv.AddScalar("margin_is_top", "1", "1: the largest gain searched was stable");
    const int nominal = csv.AddScalar("nominal_stable", "1", "1: stable at the file's settings");
    const int runs = csv.AddScalar("runs", "1", "door runs the search took");
    csv.Reserve(j["cells"].size());
    for (const auto& cell : j["cells"]) {
      if (cell["controller"] != name) continue;
      csv.NewRow();
      csv.Set(k, JsonDouble(cell, "stiffness"));
      csv.Set(d, JsonDouble(cell, "damping"));
      csv.Set(m, JsonDouble(cell, "mass"));
      csv.Set(margin, JsonDouble(cell, "margin"));
      csv.Set(top, cell.value("margin_is_top", false) ? 1.0 : 0.0);
      csv.Set(nominal, cell.value("nominal_stable", false) ? 1.0 : 0.0);
      csv.Set(runs, static_cast<double>(cell["runs"].size()));
    }
    WriteCsv(csv, (fs::path(out) / ("door_sweep_" + name + ".csv")).string());
  }
  const std::string note = RunPlotScript("plot_door_sweep.py", {out});
  WriteFileAtomically((fs::path(out) / "report.md").string(), DoorSweepReport(j, note.empty()));
  return note;
}

}  // namespace s4c::scenarios
