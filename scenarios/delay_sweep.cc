#include <s4c/scenarios/delay_sweep.h>

#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/limits.h>
#include <s4c/controller/teleop/registry.h>
#include <s4c/controller/teleop/supervisor.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/data_paths.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/settings.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Cycles of `ms` at `period` [s]; -1 if `ms` is not a whole number of cycles, or more than any
// link holds (so that a typo such as 1e12 converts to no int out of range).
int Cycles(double ms, double period) {
  const double cycles = ms / (1000.0 * period);
  const double whole = std::round(cycles);
  if (!(whole >= 0 && whole < 1e6)) return -1;
  return std::abs(cycles - whole) <= 1e-9 * std::max(1.0, whole) ? static_cast<int>(whole) : -1;
}

std::string Ms(double ms) { return FormatNumber(ms) + " ms"; }

// The mean over the joints, of the finite entries (NaN if none).
double JointMean(const JointVector& v) {
  double sum = 0;
  int n = 0;
  for (Eigen::Index j = 0; j < v.size(); ++j)
    if (std::isfinite(v(j))) sum += v(j), ++n;
  return n ? sum / n : kNaN;
}

// The mean of the headline joints J2 and J4, where the hard contact's weight puts its torque
// (at J1 and J3 it puts almost none, so a ratio there says little).
double HeadlineMean(const JointVector& v) { return v.size() < 4 ? kNaN : 0.5 * (v(1) + v(3)); }

FaultSummary Summary(const FirstFault& f, const std::string& description) {
  FaultSummary s;
  if (!f.happened) return s;
  s.happened = true;
  // The run loop names the arm first ("follower: velocity limit at joint 4, ...").
  s.side = f.arm < 0 ? "clock" : description.substr(0, description.find(':'));
  s.what = f.arm < 0 ? std::string(ToString(f.clock_status)) : std::string(ToString(f.fault));
  s.joint = f.joint + 1;
  s.time = f.t;
  return s;
}

const char* OnOff(bool on) { return on ? "on" : "off"; }

// The per-joint transparency metrics a run of each kind reports (TrialMetrics, DoorMetrics).
struct JointMetric {
  const char* key;
  const char* title;
  const char* unit;
  JointVector TrialMetrics::*trial;
  JointVector DoorMetrics::*door;
};
const std::vector<JointMetric>& JointMetrics(const std::string& kind) {
  static const std::vector<JointMetric> free_motion = {
      {"tracking_nrmse", "Position tracking NRMSE(q_f, q_l)", "%", &TrialMetrics::tracking_nrmse, nullptr},
      {"leader_impedance", "Leader impedance RMS(tau_h_hat) / RMS(q_l - q_l(0))", "N m/rad", &TrialMetrics::leader_impedance, nullptr}};
  static const std::vector<JointMetric> hard_contact = {
      {"force_tracking_nrmse", "Force tracking NRMSE(tau_e_hat, tau_h_hat)", "%", &TrialMetrics::force_tracking_nrmse, nullptr},
      {"z11", "Maximum transmittable impedance Z11 = RMS(tau_h_hat) / RMSE(q_l - q_f)", "N m/rad", &TrialMetrics::z11, nullptr}};
  static const std::vector<JointMetric> door = {
      {"tracking_contact", "Position tracking NRMSE(q_f, q_l) in contact", "%", nullptr, &DoorMetrics::tracking_contact},
      {"force_tracking_contact", "Force tracking NRMSE(tau_e_hat, tau_h_hat) in contact", "%", nullptr,
       &DoorMetrics::force_tracking_contact}};
  return kind == "free_motion" ? free_motion : kind == "hard_contact" ? hard_contact : door;
}

json ChannelJson(double min_energy, const double observed[2], const double dissipated[2], const double damping[2]) {
  return {{"min_energy", JsonNumber(min_energy)},
          {"observed_min", {JsonNumber(observed[0]), JsonNumber(observed[1])}},
          {"dissipated", {JsonNumber(dissipated[0]), JsonNumber(dissipated[1])}},
          {"damping_fraction", {JsonNumber(damping[0]), JsonNumber(damping[1])}}};
}

}  // namespace

void ApplyDelayPoint(const DelayPoint& p, double period, BilateralConfig* b) {
  b->link.delay_cycles = std::max(0, Cycles(p.delay_ms, period));
  b->link.jitter_cycles = std::max(0, Cycles(p.jitter_ms, period));
  b->link.loss = p.loss;
  for (ArmSideConfig* side : {&b->leader, &b->follower}) {
    side->passivity.controller = p.passivity;
    side->link_policy.max_delay = std::max(side->link_policy.max_delay, kSweepMaxDelay);
  }
}

std::vector<ExperimentConfig> PrepareDelaySweep(const DelaySweepOptions& o, DoorStudyConfig* door_out) {
  DoorStudyConfig unused;
  DoorStudyConfig* door = door_out ? door_out : &unused;
  auto count = [](size_t n, const char* flag, const char* what) {
    if (n == 0) throw ConfigError(std::string(flag) + ": expected at least one " + what + ", found none");
    if (n > static_cast<size_t>(limits::kMaxSweepValues))
      throw ConfigError(std::string(flag) + ": expected at most " + std::to_string(limits::kMaxSweepValues) + " " + what +
                        "s (limits::kMaxSweepValues), found " + std::to_string(n));
  };
  count(o.delays_ms.size(), "--delays", "delay");
  count(o.controllers.size(), "--controllers", "controller");
  count(o.passivity.size(), "--passivity", "setting");
  if (o.trials < 1 || o.trials > limits::kMaxTrials)
    throw ConfigError("--trials: expected 1 to " + std::to_string(limits::kMaxTrials) + ", found " + std::to_string(o.trials));
  for (const auto& [d, flag] : {std::pair<double, const char*>{o.duration, "--duration"}, {o.door_duration, "--door-duration"}})
    if (!(d >= 0 && d <= limits::kMaxSimulatedSeconds))
      throw ConfigError(std::string(flag) + ": expected 0 (the file's) or > 0 and <= " + FormatNumber(limits::kMaxSimulatedSeconds) +
                        " s (24 h), found " + FormatNumber(d));
  if (!(o.loss >= 0 && o.loss < 1)) throw ConfigError("--loss: expected 0 <= loss < 1, found " + FormatNumber(o.loss));
  std::set<std::string> names;
  for (const auto& c : o.controllers) {
    if (!IsRegisteredController(c)) {
      std::string known;
      for (const auto& n : ControllerNames()) known += (known.empty() ? "" : ", ") + n;
      throw ConfigError("--controllers: expected names of " + known + ", found '" + c + "'");
    }
    if (!names.insert(c).second) throw ConfigError("--controllers: expected each controller once, found '" + c + "' twice");
  }
  if (o.passivity.size() == 2 && o.passivity[0] == o.passivity[1])
    throw ConfigError(std::string("--passivity: expected off and on once each, found '") + OnOff(o.passivity[0]) + "' twice");
  if (o.passivity.size() > 2) throw ConfigError("--passivity: expected off, on or off,on, found " + std::to_string(o.passivity.size()) + " values");

  std::vector<ExperimentConfig> experiments;
  for (int k = 0; k < 2; ++k) {
    ExperimentConfig e = LoadExperiment(ModelPath(k == 0 ? o.free_scenario : o.contact_scenario));
    const char* flag = k == 0 ? "--free" : "--contact";
    const ExperimentKind expected = k == 0 ? ExperimentKind::kFreeMotion : ExperimentKind::kHardContact;
    if (e.kind != expected)
      throw ConfigError(std::string(flag) + ": expected a " + EnumToString(expected) + " scenario, found " + e.file + " of kind " +
                        EnumToString(e.kind));
    if (o.magnitude < 0 || o.magnitude >= e.magnitudes())
      throw ConfigError("--magnitude: expected 0 to " + std::to_string(e.magnitudes() - 1) + " (the magnitudes of " + e.file +
                        "), found " + std::to_string(o.magnitude));
    if (o.duration > 0) e.duration = o.duration;
    e.trials = o.trials;
    e.controllers = o.controllers;
    try {
      e.Validate();
    } catch (const FieldError& error) {
      throw ConfigError(e.file + ": " + error.what() +
                        (o.duration > 0 ? " (with --duration " + FormatNumber(o.duration) + ")" : std::string()));
    }
    experiments.push_back(e);
  }
  if (o.door) {
    *door = LoadDoorStudy(ModelPath(o.door_scenario));
    door->settings.controllers = o.controllers;
    if (o.door_duration > 0) door->duration = o.door_duration;
    try {
      door->Validate();
    } catch (const FieldError& error) {
      throw ConfigError(door->file + ": " + error.what() +
                        (o.door_duration > 0 ? " (with --door-duration " + FormatNumber(o.door_duration) + ")" : std::string()));
    }
  }
  // The grid's delays: whole cycles of every scene, within the in-process link's queue.
  std::vector<std::pair<std::string, double>> periods;
  for (const auto& e : experiments) periods.emplace_back(e.file, LoadScene(ModelPath(e.scene)).control_period);
  if (o.door) periods.emplace_back(door->file, LoadScene(ModelPath(door->scene)).control_period);
  std::vector<double> all = o.delays_ms;
  if (o.door) all.insert(all.end(), kDoorDelaysMs.begin(), kDoorDelaysMs.end());
  std::set<double> seen;
  for (size_t i = 0; i < o.delays_ms.size(); ++i)
    if (!seen.insert(o.delays_ms[i]).second)
      throw ConfigError("--delays: expected each delay once, found " + Ms(o.delays_ms[i]) + " twice");
  for (const auto& [file, period] : periods) {
    const std::string cycle = FormatNumber(1000 * period) + " ms control cycle of " + file;
    const std::string queue = std::to_string(InProcessChannel::kCapacity) + " cycles (" +
                              FormatNumber(1000 * period * InProcessChannel::kCapacity) + " ms)";
    if (!(o.jitter_ms >= 0) || (o.jitter_ms / (1000 * period) < InProcessChannel::kCapacity && Cycles(o.jitter_ms, period) < 0))
      throw ConfigError("--jitter: expected a non-negative multiple of the " + cycle + ", found " + FormatNumber(o.jitter_ms));
    if (!(o.jitter_ms / (1000 * period) < InProcessChannel::kCapacity))
      throw ConfigError("--jitter: expected less than the in-process link's queue of " + queue + ", found " +
                        FormatNumber(o.jitter_ms) + " ms");
    for (const double d : all) {
      const std::string multiples = "--delays: expected non-negative multiples of the " + cycle + ", found " + FormatNumber(d);
      if (!(d >= 0)) throw ConfigError(multiples);
      const double in_flight = (d + o.jitter_ms) / (1000 * period);
      if (in_flight < InProcessChannel::kCapacity && Cycles(d, period) < 0) throw ConfigError(multiples);
      if (!(in_flight < InProcessChannel::kCapacity))
        throw ConfigError("--delays: " + Ms(d) + " with " + Ms(o.jitter_ms) + " of jitter is " + FormatNumber(in_flight) +
                          " cycles in flight; the in-process link holds fewer than " + queue);
    }
  }
  const size_t runs = experiments.size() * o.controllers.size() * o.passivity.size() *
                          (o.delays_ms.size() * static_cast<size_t>(o.trials)) +
                      (o.door ? o.controllers.size() * o.passivity.size() * kDoorDelaysMs.size() : 0);
  if (runs > static_cast<size_t>(limits::kMaxSweepGridPoints))
    throw ConfigError("the grid: expected at most " + std::to_string(limits::kMaxSweepGridPoints) +
                      " runs (limits::kMaxSweepGridPoints), found " + std::to_string(runs) +
                      " (2 experiments x controllers x passivity settings x delays x trials, plus the door's)");
  return experiments;
}

namespace {

// The jobs, in the order of metrics.json: experiment, controller, passivity off/on, delay,
// trial; then the door study's runs. experiment -1: the door.
struct DelayJob {
  int experiment;
  std::string controller;
  bool pc;
  double delay;
  int trial;
  std::string name;
};

std::vector<DelayJob> DelayJobs(const DelaySweepResult& planned) {
  const DelaySweepOptions& o = planned.options;
  std::vector<DelayJob> jobs;
  for (size_t x = 0; x < planned.experiments.size(); ++x)
    for (const auto& c : o.controllers)
      for (const bool pc : o.passivity)
        for (const double d : o.delays_ms)
          for (int t = 0; t < o.trials; ++t)
            jobs.push_back({static_cast<int>(x), c, pc, d, t,
                            planned.experiments[x].name + "/" + c + " PC " + OnOff(pc) + " " + Ms(d) + " t" + std::to_string(t)});
  if (o.door)
    for (const auto& c : o.controllers)
      for (const bool pc : o.passivity)
        for (const double d : kDoorDelaysMs) jobs.push_back({-1, c, pc, d, 0, "door/" + c + " PC " + OnOff(pc) + " " + Ms(d)});
  return jobs;
}

}  // namespace

DelaySweepResult PlanDelaySweep(const DelaySweepOptions& o) {
  DelaySweepResult r;
  r.options = o;
  r.experiments = PrepareDelaySweep(o, &r.door);
  std::sort(r.options.delays_ms.begin(), r.options.delays_ms.end());
  return r;
}

std::vector<std::string> DelaySweepJobNames(const DelaySweepResult& planned) {
  std::vector<std::string> names;
  for (const DelayJob& j : DelayJobs(planned)) names.push_back(j.name);
  return names;
}

DelaySweepResult RunDelaySweep(const DelaySweepOptions& o, const std::string& out,
                               const std::function<void(int, int, const std::string&)>& progress, const Parallel& parallel) {
  DelaySweepResult r = PlanDelaySweep(o);
  // An output folder that cannot be made is refused before the runs, not after them.
  if (!out.empty()) fs::create_directories(out);
  const auto start = std::chrono::steady_clock::now();
  using Job = DelayJob;
  const std::vector<Job> jobs = DelayJobs(r);
  std::vector<double> periods;
  for (const ExperimentConfig& base : r.experiments) {
    periods.push_back(LoadScene(ModelPath(base.scene)).control_period);
    if (o.logs && !out.empty()) fs::create_directories(fs::path(out) / "trials" / base.name);
  }
  const double door_period = o.door ? LoadScene(ModelPath(r.door.scene)).control_period : 0.0;
  const std::vector<std::string> names = DelaySweepJobNames(r);
  const std::vector<int> selected = ShardJobs(static_cast<int>(jobs.size()), parallel.shard);
  std::vector<DelayRun> runs(jobs.size());
  RunJobs(names, selected, parallel.workers, [&](int i) {
    const Job& job = jobs[static_cast<size_t>(i)];
    DelayRun& run = runs[static_cast<size_t>(i)];
    run.point = {job.delay, o.jitter_ms, o.loss, job.pc};
    if (job.experiment < 0) {
      run.experiment = "door";
      run.door_run = true;
      DoorStudyConfig config = r.door;
      ApplyDelayPoint(run.point, door_period, &config.settings.bilateral);
      // As `s4c door` runs it: the whole plan, no renders.
      const DoorLog log = RunDoorTrial(config, job.controller);
      run.door = ScoreDoor(config, log);
      run.stable = DoorRunStable(log, &run.max_separation);
      run.fault = Summary(log.first_fault, log.fault_description);
      return;
    }
    const ExperimentConfig& base = r.experiments[static_cast<size_t>(job.experiment)];
    run.experiment = base.name;
    ExperimentConfig e = base;
    ApplyDelayPoint(run.point, periods[static_cast<size_t>(job.experiment)], &e.bilateral);
    const TrialLog log = RunTrial(e, job.controller, o.magnitude, job.trial);
    run.metrics = Score(e, log);
    run.metrics.controller = job.controller;
    run.metrics.magnitude = o.magnitude;
    run.metrics.trial = job.trial;
    run.stable = run.metrics.stable();
    run.max_separation = run.metrics.max_position_error;
    run.fault = Summary(log.first_fault, log.fault_description);
    if (o.logs && !out.empty()) {
      const std::string name = job.controller + "_pc" + OnOff(job.pc) + "_" + FormatNumber(job.delay) + "ms_m" +
                               std::to_string(o.magnitude) + "_t" + std::to_string(job.trial) + ".csv";
      log.WriteCsv((fs::path(out) / "trials" / base.name / name).string());
      run.csv = (fs::path("trials") / base.name / name).string();
    }
  }, [&](int done, int total, const std::string& name) {
    // The job's name, and whether its run was stable (known: the job has finished).
    if (!progress) return;
    const auto it = std::find(names.begin(), names.end(), name);
    const bool unstable = it != names.end() && !runs[static_cast<size_t>(it - names.begin())].stable;
    progress(done, total, name + (unstable ? ": unstable" : ""));
  });
  for (const int i : selected) r.runs.push_back(std::move(runs[static_cast<size_t>(i)]));
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

json DelaySweepMetrics(const DelaySweepResult& r) {
  const DelaySweepOptions& o = r.options;
  json j;
  j["wall_seconds"] = r.wall_seconds;
  json passivity = json::array();
  for (const bool pc : o.passivity) passivity.push_back(OnOff(pc));
  j["options"] = {{"delays_ms", o.delays_ms},
                  {"jitter_ms", o.jitter_ms},
                  {"loss", o.loss},
                  {"controllers", o.controllers},
                  {"passivity", passivity},
                  {"trials", o.trials},
                  {"magnitude", o.magnitude},
                  {"door", o.door},
                  {"door_delays_ms", o.door ? json(kDoorDelaysMs) : json::array()},
                  {"max_delay", kSweepMaxDelay},
                  {"link_capacity_cycles", InProcessChannel::kCapacity}};
  j["experiments"] = json::array();
  for (const auto& e : r.experiments) {
    const double period = LoadScene(ModelPath(e.scene)).control_period;
    j["experiments"].push_back({{"name", e.name},
                                {"file", e.file},
                                {"kind", e.kind == ExperimentKind::kFreeMotion ? "free_motion" : "hard_contact"},
                                {"force_gain", ForceGain(e)},
                                {"duration", e.duration},
                                {"control_period", period},
                                {"file_max_delay", e.bilateral.leader.link_policy.max_delay},
                                {"settings", SettingsJson(e)}});
  }
  if (o.door) {
    const DoorStudyConfig& d = r.door;
    j["experiments"].push_back({{"name", "door"},
                                {"file", d.file},
                                {"kind", "door"},
                                {"force_gain", ForceGain(d.settings)},
                                {"duration", d.duration},
                                {"control_period", LoadScene(ModelPath(d.scene)).control_period},
                                {"file_max_delay", d.settings.bilateral.leader.link_policy.max_delay},
                                {"settings", SettingsJson(d.settings)}});
    j["experiments"].back()["settings"].erase("kind");
  }
  j["runs"] = json::array();
  for (const DelayRun& run : r.runs) {
    json jr = {{"experiment", run.experiment},
               {"controller", run.door_run ? run.door.controller : run.metrics.controller},
               {"delay_ms", run.point.delay_ms},
               {"jitter_ms", run.point.jitter_ms},
               {"loss", run.point.loss},
               {"passivity", OnOff(run.point.passivity)},
               {"stable", run.stable},
               {"max_separation", run.max_separation}};
    if (run.fault.happened)
      jr["first_fault"] = {{"side", run.fault.side}, {"what", run.fault.what}, {"joint", run.fault.joint}, {"time", run.fault.time}};
    else
      jr["first_fault"] = nullptr;
    std::string kind;
    if (run.door_run) {
      const DoorMetrics& m = run.door;
      kind = "door";
      jr["faults"] = m.faults;
      jr["channel"] = ChannelJson(m.channel_min_energy, m.observed_min, m.dissipated, m.damping_fraction);
      jr["opened"] = m.opened();
      jr["time_to_open"] = JsonNumber(m.time_to_open);
      jr["time_to_unlatch"] = JsonNumber(m.time_to_unlatch);
      jr["max_door_angle"] = m.max_door_angle;
      jr["peak_contact_force"] = m.peak_contact_force;
      jr["operator_work"] = m.operator_work;
      jr["tracking_free"] = JsonArray(m.tracking_free);
      jr["tracking_free_mean"] = JsonNumber(JointMean(m.tracking_free));
    } else {
      const TrialMetrics& m = run.metrics;
      for (const auto& e : r.experiments)
        if (e.name == run.experiment) kind = e.kind == ExperimentKind::kFreeMotion ? "free_motion" : "hard_contact";
      jr["magnitude"] = m.magnitude;
      jr["trial"] = m.trial;
      jr["faults"] = m.faults;
      jr["channel"] = ChannelJson(m.channel_min_energy, m.observed_min, m.dissipated, m.damping_fraction);
      jr["min_energy"] = m.min_energy;
      if (!run.csv.empty()) jr["csv"] = run.csv;
    }
    jr["kind"] = kind;
    for (const JointMetric& jm : JointMetrics(kind)) {
      const JointVector& v = run.door_run ? run.door.*jm.door : run.metrics.*jm.trial;
      jr[jm.key] = JsonArray(v);
      jr[std::string(jm.key) + "_mean"] = JsonNumber(JointMean(v));
      jr[std::string(jm.key) + "_j24"] = JsonNumber(HeadlineMean(v));
    }
    j["runs"].push_back(jr);
  }
  return j;
}

namespace {

// The runs of one experiment, controller and passivity setting at one delay.
std::vector<const json*> RunsAt(const json& j, const std::string& experiment, const std::string& controller, const std::string& pc,
                                double delay) {
  std::vector<const json*> v;
  for (const auto& run : j["runs"])
    if (run.value("experiment", "") == experiment && run.value("controller", "") == controller &&
        run.value("passivity", "") == pc && JsonDouble(run, "delay_ms") == delay)
      v.push_back(&run);
  return v;
}

// The mean over the runs of a number, NaN where none has one.
double MeanOf(const std::vector<const json*>& runs, const std::function<double(const json&)>& f) {
  std::vector<double> v;
  for (const json* r : runs) v.push_back(f(*r));
  return Summarize(v).mean;
}

// A run's number by key; "channel.min_energy" and "channel.dissipated" (both sides summed)
// read the passivity observer's entry.
double RunValue(const json& run, const std::string& key) {
  const json& ch = run.value("channel", json::object());
  if (key == "channel.min_energy") return JsonDouble(ch, "min_energy");
  if (key == "channel.dissipated") return JsonDouble(ch.value("dissipated", json()), 0) + JsonDouble(ch.value("dissipated", json()), 1);
  return JsonDouble(run, key);
}

std::string FaultCell(const std::vector<const json*>& runs) {
  if (runs.empty()) return "";
  for (const json* r : runs)
    if (r->value("faults", 0) > 0) {
      const json& f = (*r)["first_fault"];
      if (f.is_null()) return "fault";
      std::string joint = f.value("joint", 0) > 0 ? " J" + std::to_string(f.value("joint", 0)) : "";
      return "**fault** " + f.value("side", "") + joint + " " + f.value("what", "") + ", " + Num(JsonDouble(f, "time"), 3) + " s";
    }
  for (const json* r : runs)
    if (!r->value("stable", false)) return "**apart** " + Num(JsonDouble(*r, "max_separation"), 3) + " rad";
  return "ok";
}

}  // namespace

std::string DelaySweepReport(const json& j, bool plots) {
  const json& o = j["options"];
  std::vector<double> delays;
  for (const auto& d : o["delays_ms"]) delays.push_back(JsonDouble(d));
  std::vector<std::string> controllers, pcs;
  for (const auto& c : o["controllers"]) controllers.push_back(c.get<std::string>());
  for (const auto& p : o["passivity"]) pcs.push_back(p.get<std::string>());
  std::ostringstream md;
  md << "# Delay sweep: the controllers under a delayed link, passivity controller off and on\n\n"
     << "Every controller on the in-process link at each one-way delay, with " << Num(JsonDouble(o, "jitter_ms"))
     << " ms of jitter (uniform, added to the delay) and a loss of " << Num(JsonDouble(o, "loss")) << ", magnitude "
     << o.value("magnitude", 0) << ", " << o.value("trials", 1) << " trial(s) per point, passivity controller "
     << (pcs.size() == 2 ? "off and on" : pcs.empty() ? "" : pcs[0])
     << " (`controller: passivity: {controller: on}` on both sides, docs/delay.md). \"0 ms\" is the in-process "
        "link's floor of one cycle (2 ms): the sides update before either sends, so a message is read one cycle "
        "after it was sent at the earliest. Every run raises both sides' `link_policy.max_delay` to "
     << Num(JsonDouble(o, "max_delay"))
     << " s (the files' value is given below): below the measured one-way delay a side would hold its arm "
        "(unlinked) instead of running the law, and the sweep would measure the hold. Stable: no supervisor fault "
        "and the arms never more than 0.5 rad apart. Channel energy: the lowest, over the run, of what the channel "
        "(both sides' coupling terms and the link) has absorbed, summed over the joints, from the passivity observer "
        "at both ports (E_in_l + E_in_f - E_out_l - E_out_f); below zero the channel generated energy.\n\n";
  md << "| experiment | file | kind | Cf | duration [s] | the file's max_delay [s] |\n|---|---|---|---|---|---|\n";
  for (const auto& e : j["experiments"])
    md << "| " << e.value("name", "") << " | `" << e.value("file", "") << "` | " << e.value("kind", "") << " | "
       << Num(JsonDouble(e, "force_gain")) << " | " << Num(JsonDouble(e, "duration")) << " | "
       << Num(JsonDouble(e, "file_max_delay")) << " |\n";
  md << "\n";
  double lowest_on = kNaN;
  std::string lowest_on_where;
  int faults_on = 0, runs_on = 0;
  for (const auto& run : j["runs"]) {
    if (run.value("passivity", "") != "on") continue;
    ++runs_on, faults_on += run.value("faults", 0) > 0;
    const double e = JsonDouble(run["channel"], "min_energy");
    if (std::isfinite(e) && !(e >= lowest_on)) {
      lowest_on = e;
      lowest_on_where = run.value("controller", "") + ", " + run.value("experiment", "") + ", " + Num(JsonDouble(run, "delay_ms")) + " ms";
    }
  }
  if (runs_on > 0)
    md << "With the passivity controller on: " << faults_on << " of " << runs_on
       << " runs faulted; the lowest channel energy of any run was " << Num(lowest_on, 3) << " J"
       << (lowest_on_where.empty() ? "" : " (" + lowest_on_where + ")") << ".\n\n";
  for (const auto& e : j["experiments"]) {
    const std::string name = e.value("name", ""), kind = e.value("kind", "");
    std::vector<double> at = delays;
    if (kind == "door") {
      at.clear();
      for (const auto& d : o["door_delays_ms"]) at.push_back(JsonDouble(d));
    }
    md << "## " << name << " (" << kind << ", Cf = " << Num(JsonDouble(e, "force_gain")) << ")\n\n";
    // Where each controller first faults.
    md << "### Stability: the smallest delay at which each controller faults\n\n| controller |";
    for (const auto& pc : pcs) md << " PC " << pc << ": first fault | PC " << pc << ": lowest channel energy [J] |";
    md << "\n|---|";
    for (size_t i = 0; i < pcs.size(); ++i) md << "---|---|";
    md << "\n";
    for (const auto& c : controllers) {
      md << "| " << c << " |";
      for (const auto& pc : pcs) {
        std::string first = "none up to " + Num(at.empty() ? kNaN : at.back()) + " ms";
        double lowest = kNaN;
        for (const double d : at) {
          const auto runs = RunsAt(j, name, c, pc, d);
          bool faulted = false;
          for (const json* r : runs) {
            faulted = faulted || r->value("faults", 0) > 0;
            const double low = JsonDouble((*r)["channel"], "min_energy");
            if (std::isfinite(low) && !(low >= lowest)) lowest = low;
          }
          if (faulted && first.rfind("none", 0) == 0) first = "**" + Num(d) + " ms**";
        }
        md << " " << first << " | " << Num(lowest, 3) << " |";
      }
      md << "\n";
    }
    md << "\nEvery point (first fault: side, joint, guard, time; apart: the arms separated without a fault):\n\n"
       << "| controller | PC |";
    for (const double d : at) md << " " << Num(d) << " ms |";
    md << "\n|---|---|";
    for (size_t i = 0; i < at.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& c : controllers)
      for (const auto& pc : pcs) {
        md << "| " << c << " | " << pc << " |";
        for (const double d : at) md << " " << FaultCell(RunsAt(j, name, c, pc, d)) << " |";
        md << "\n";
      }
    md << "\n";
    // Transparency at the reference and the headline delays.
    std::vector<double> shown;
    for (const double d : {0.0, 20.0, 50.0, 100.0})
      if (std::find(at.begin(), at.end(), d) != at.end()) shown.push_back(d);
    std::vector<std::pair<std::string, std::string>> metrics;
    if (kind == "door") {
      metrics = {{"tracking_contact_mean", "Position tracking NRMSE(q_f, q_l) in contact, mean over J1-J4 [%]"},
                 {"force_tracking_contact_mean", "Force tracking NRMSE(tau_e_hat, tau_h_hat) in contact, mean over J1-J4 [%]"},
                 {"time_to_open", "Time to open the door [s] (n/a: not opened)"},
                 {"peak_contact_force", "Peak contact force on the follower [N]"}};
    } else if (kind == "free_motion") {
      metrics = {{"tracking_nrmse_mean", "Position tracking NRMSE(q_f, q_l), mean over J1-J4 [%]"},
                 {"leader_impedance_mean", "Leader impedance RMS(tau_h_hat) / RMS(q_l - q_l(0)), mean over J1-J4 [N m/rad]"},
                 {"min_energy", "Two-port energy, lowest: integral(tau_h dq_l - tau_e dq_f) dt, true torques [J]"}};
    } else {
      // J2 and J4: the weight loads them; at J1 and J3 it puts almost no torque.
      metrics = {{"force_tracking_nrmse_j24", "Force tracking NRMSE(tau_e_hat, tau_h_hat), mean of J2 and J4 [%]"},
                 {"z11_j24", "Maximum transmittable impedance Z11 = RMS(tau_h_hat) / RMSE(q_l - q_f), mean of J2 and J4 [N m/rad]"},
                 {"min_energy", "Two-port energy, lowest: integral(tau_h dq_l - tau_e dq_f) dt, true torques [J]"}};
    }
    metrics.push_back({"channel.min_energy", "Channel energy, lowest over the run, summed over the joints [J] (observer)"});
    metrics.push_back({"channel.dissipated", "Energy the passivity controller dissipated, both sides [J]"});
    if (!shown.empty()) {
      md << "### Transparency at " ;
      for (size_t i = 0; i < shown.size(); ++i) md << (i ? ", " : "") << Num(shown[i]);
      md << " ms (0 ms: the reference), PC off vs on\n\nMean over the trials; `†`: a run at that point faulted or "
            "separated (its metric describes a run the supervisor stopped). Per joint: metrics.json.\n\n";
      for (const auto& [key, title] : metrics) {
        md << "**" << title << "**\n\n| controller |";
        for (const double d : shown)
          for (const auto& pc : pcs) md << " " << Num(d) << " ms " << pc << " |";
        md << "\n|---|";
        for (size_t i = 0; i < shown.size() * pcs.size(); ++i) md << "---|";
        md << "\n";
        for (const auto& c : controllers) {
          md << "| " << c << " |";
          for (const double d : shown)
            for (const auto& pc : pcs) {
              const auto runs = RunsAt(j, name, c, pc, d);
              bool unstable = false;
              for (const json* r : runs) unstable = unstable || !r->value("stable", false);
              const std::string k = key;
              md << " " << Num(MeanOf(runs, [&k](const json& r) { return RunValue(r, k); }), 3) << (unstable ? " †" : "") << " |";
            }
          md << "\n";
        }
        md << "\n";
      }
    }
    if (plots) md << "![stability and energy of " << name << "](delay_sweep_" << name << ".png)\n\n";
  }
  md << "Wall time of the sweep: " << Num(JsonDouble(j, "wall_seconds")) << " s.\n";
  return md.str();
}

std::string WriteDelaySweepReport(const std::string& out, const DelaySweepResult& r) {
  return WriteDelaySweepReport(out, DelaySweepMetrics(r));
}

std::string WriteDelaySweepReport(const std::string& out, const json& j) {
  fs::create_directories(out);
  const std::string metrics_file = (fs::path(out) / "metrics.json").string();
  WriteFileAtomically(metrics_file, j.dump(1) + "\n");
  {
    // One row per run: the point, the outcome, the channel, and every per-joint metric's mean.
    std::ostringstream csv;
    const std::vector<std::string> means = {"tracking_nrmse_mean",         "leader_impedance_mean", "force_tracking_nrmse_mean",
                                            "force_tracking_nrmse_j24",    "z11_mean",              "z11_j24",
                                            "tracking_contact_mean",       "force_tracking_contact_mean"};
    csv << "experiment,kind,controller,delay_ms,jitter_ms,loss,passivity,magnitude,trial,faults,stable,fault_side,fault_joint,"
           "fault_what,fault_time_s,channel_min_energy_J,observed_min_leader_J,observed_min_follower_J,dissipated_leader_J,"
           "dissipated_follower_J,damping_fraction_leader,damping_fraction_follower,min_energy_J,max_separation_rad";
    for (const auto& m : means) csv << "," << m;
    csv << "\n";
    auto num = [](double v) { return std::isfinite(v) ? FormatNumber(v) : std::string(); };
    for (const auto& run : j["runs"]) {
      const json& f = run["first_fault"];
      const json& ch = run["channel"];
      csv << run.value("experiment", "") << "," << run.value("kind", "") << "," << run.value("controller", "") << ","
          << num(JsonDouble(run, "delay_ms")) << "," << num(JsonDouble(run, "jitter_ms")) << "," << num(JsonDouble(run, "loss")) << ","
          << run.value("passivity", "") << "," << num(JsonDouble(run, "magnitude")) << "," << num(JsonDouble(run, "trial")) << ","
          << run.value("faults", 0) << "," << (run.value("stable", false) ? 1 : 0) << ","
          << (f.is_null() ? "" : f.value("side", "")) << "," << (f.is_null() ? "" : num(JsonDouble(f, "joint"))) << ","
          << (f.is_null() ? "" : f.value("what", "")) << "," << (f.is_null() ? "" : num(JsonDouble(f, "time"))) << ","
          << num(JsonDouble(ch, "min_energy")) << "," << num(JsonDouble(ch["observed_min"], 0)) << ","
          << num(JsonDouble(ch["observed_min"], 1)) << "," << num(JsonDouble(ch["dissipated"], 0)) << ","
          << num(JsonDouble(ch["dissipated"], 1)) << "," << num(JsonDouble(ch["damping_fraction"], 0)) << ","
          << num(JsonDouble(ch["damping_fraction"], 1)) << "," << num(JsonDouble(run, "min_energy")) << ","
          << num(JsonDouble(run, "max_separation"));
      for (const auto& m : means) csv << "," << num(JsonDouble(run, m));
      csv << "\n";
    }
    WriteFileAtomically((fs::path(out) / "delay_sweep.csv").string(), csv.str());
  }
  const std::string note = RunPlotScript("plot_delay_sweep.py", {metrics_file, out});
  WriteFileAtomically((fs::path(out) / "report.md").string(), DelaySweepReport(j, note.empty()));
  return note;
}

}  // namespace s4c::scenarios
