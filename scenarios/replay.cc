#include <s4c/scenarios/replay.h>

#include <s4c/controller/estimation/filters.h>
#include <s4c/controller/io/atomic_file.h>
#include <s4c/scenarios/bilateral.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/memory.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/scenarios/scoring.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

namespace fs = std::filesystem;
using nlohmann::json;

namespace s4c::scenarios {

namespace {

// Around the loop: the world's leader posed at the logged q (a ghost), then one trace row per
// cycle and the logged leader moved on.
class ReplayHooks final : public LoopHooks {
 public:
  ReplayHooks(sim::World& world, LoggedArm& player, const GroupLog& log, const std::vector<char>& contact, Log& trace)
      : world_(world), ghost_(world.arm("leader")), player_(player), log_(log), contact_(contact), trace_(trace),
        ch_{trace.Index("t"), trace.Index("q_f_log"), trace.Index("q_f_sim"), trace.Index("ext_f_log"),
            trace.Index("ext_f_sim"), trace.Index("ext_l_log"), trace.Index("q_l_log"), trace.Index("compared"),
            trace.Index("contact"), trace.Index("sat_f")} {}

  void BeforeCycle(const RunLoop&) override {
    mjData* d = world_.data();
    const mjModel* m = world_.model();
    const int r = player_.row();
    const auto& ids = ghost_.joint_ids();
    for (size_t k = 0; k < ids.size() && static_cast<int>(k) < log_.config.dof; ++k) {
      d->qpos[m->jnt_qposadr[ids[k]]] = log_.q_leader()(r, static_cast<int>(k));
      d->qvel[m->jnt_dofadr[ids[k]]] = 0.0;
    }
  }

  void AfterCycle(const RunLoop& loop) override {
    const int r = player_.row();
    if (trace_.NewRow()) {
      const Message& in = loop.last_received(0);
      const bool heard = in.q.size() == log_.config.dof;
      trace_.Set(ch_[0], log_.t(r));
      trace_.Set(ch_[1], log_.q_follower().row(r));
      trace_.Set(ch_[3], log_.ext_follower().row(r));
      trace_.Set(ch_[5], log_.ext_leader().row(r));
      trace_.Set(ch_[6], log_.q_leader().row(r));
      if (heard) {
        trace_.Set(ch_[2], in.q);
        trace_.Set(ch_[4], in.tau_ext);
      }
      trace_.Set(ch_[7], heard ? 1.0 : 0.0);
      trace_.Set(ch_[8], contact_[r] ? 1.0 : 0.0);
      const Controller& follower = *loop.arm(1).controller;
      SaturationFlags(follower.saturated_joints(), follower.dof(), &flags_);
      trace_.Set(ch_[9], flags_);
    }
    player_.Advance();
  }

 private:
  sim::World& world_;
  sim::SimArm& ghost_;
  LoggedArm& player_;
  const GroupLog& log_;
  const std::vector<char>& contact_;
  Log& trace_;
  std::array<int, 10> ch_;
  JointVector flags_;
};

Log MakeReplayTrace(int n, std::size_t rows, double duration) {
  Log log;
  log.AddScalar("t", "s", "time of the log row");
  log.AddJoints("q_f_log", "rad", n, "follower q as logged (the leader's 'desired': as the leader received it)");
  log.AddJoints("q_f_sim", "rad", n, "simulated follower q as the played leader received it over the same link");
  log.AddJoints("ext_f_log", "N m", n, "follower external-torque estimate as logged (as the leader received it)");
  log.AddJoints("ext_f_sim", "N m", n, "simulated follower estimate as the played leader received it");
  log.AddJoints("ext_l_log", "N m", n, "leader's own estimate as logged (sent to the simulated follower)");
  log.AddJoints("q_l_log", "rad", n, "leader q as logged (played to the simulated follower)");
  log.AddScalar("compared", "1", "1: the simulated follower had been heard (the row is compared)");
  log.AddScalar("contact", "1", "1: the row lies in a contact segment (rule in report.md)");
  log.AddJoints("sat_f", "1", n, "1 where the simulated follower's supervisor clamped the joint's torque at its limit");
  // The played log is in memory already; the trace is as long again.
  ReserveLog(&log, rows, "replay", duration);
  return log;
}

ReplayErrors Compare(const Log& trace, const std::vector<char>& contact, bool in_contact, int n) {
  ReplayErrors e;
  for (JointVector* v : {&e.q_rms, &e.q_max, &e.ext_rms, &e.ext_max, &e.ext_logged_rms}) v->setZero(n);
  const Log::View ql = trace.Values("q_f_log"), qs = trace.Values("q_f_sim"), el = trace.Values("ext_f_log"),
                  es = trace.Values("ext_f_sim"), cmp = trace.Values("compared");
  for (Eigen::Index r = 0; r < ql.rows(); ++r) {
    if (cmp(r, 0) != 1.0 || static_cast<bool>(contact[r]) != in_contact) continue;
    ++e.rows;
    for (int j = 0; j < n; ++j) {
      const double dq = qs(r, j) - ql(r, j), de = es(r, j) - el(r, j);
      e.q_rms(j) += dq * dq;
      e.ext_rms(j) += de * de;
      e.ext_logged_rms(j) += el(r, j) * el(r, j);
      e.q_max(j) = std::max(e.q_max(j), std::abs(dq));
      e.ext_max(j) = std::max(e.ext_max(j), std::abs(de));
    }
  }
  if (e.rows == 0) {
    for (JointVector* v : {&e.q_rms, &e.q_max, &e.ext_rms, &e.ext_max, &e.ext_logged_rms})
      v->setConstant(std::numeric_limits<double>::quiet_NaN());
    return e;
  }
  for (JointVector* v : {&e.q_rms, &e.ext_rms, &e.ext_logged_rms}) *v = (*v / e.rows).cwiseSqrt();
  return e;
}

json ErrorsJson(const ReplayErrors& e) {
  return {{"rows", e.rows},
          {"q_rms_rad", JsonArray(e.q_rms)},
          {"q_max_rad", JsonArray(e.q_max)},
          {"ext_rms_nm", JsonArray(e.ext_rms)},
          {"ext_max_nm", JsonArray(e.ext_max)},
          {"ext_logged_rms_nm", JsonArray(e.ext_logged_rms)}};
}

std::string Gains(const JointVector& v) { return Nums(v, 3, 'g', ", "); }

}  // namespace

void ReplayOptions::Validate() const {
  if (!(contact_threshold > 0) || !std::isfinite(contact_threshold))
    throw ConfigError("--contact-threshold: expected > 0 N m, found " + FormatNumber(contact_threshold));
  if (!(contact_min_time >= 0) || !std::isfinite(contact_min_time))
    throw ConfigError("--contact-min-time: expected >= 0 s, found " + FormatNumber(contact_min_time));
  if (!(contact_margin >= 0) || !std::isfinite(contact_margin))
    throw ConfigError("--contact-margin: expected >= 0 s, found " + FormatNumber(contact_margin));
}

std::vector<ReplaySegment> ContactSegments(const Eigen::MatrixXd& ext, double rate, double threshold, double min_time,
                                           double margin) {
  const int rows = static_cast<int>(ext.rows());
  const int min_rows = static_cast<int>(std::ceil(min_time * rate - 1e-9));
  const int pad = static_cast<int>(std::lround(margin * rate));
  std::vector<char> contact(rows, 0);
  for (int r = 0; r < rows;) {
    if (!(ext.row(r).cwiseAbs().maxCoeff() > threshold)) {
      ++r;
      continue;
    }
    int end = r;
    while (end < rows && ext.row(end).cwiseAbs().maxCoeff() > threshold) ++end;
    if (end - r >= std::max(min_rows, 1))
      for (int k = std::max(0, r - pad); k < std::min(rows, end + pad); ++k) contact[k] = 1;
    r = end;
  }
  std::vector<ReplaySegment> segments;
  for (int r = 0; r < rows;) {
    int end = r;
    while (end < rows && contact[end] == contact[r]) ++end;
    segments.push_back({r, end, contact[r] != 0});
    r = end;
  }
  return segments;
}

ReplayResult RunReplay(const ReplayOptions& options, const std::function<void(double, const std::string&)>& progress) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  ReplayResult r;
  r.options = options;
  r.log = ReadGroupLog(options.log_dir);
  r.notes = r.log.notes;
  const GroupLog& log = r.log;
  if (log.config.side != Role::kLeader)
    throw ConfigError(options.log_dir + "/config.txt: side: the replay reads the leader's log (it plays the leader and "
                      "simulates the follower), found side = follower");

  // The controller: the flag, else config.txt, else the folder name; config.txt and the folder
  // name must agree when both name one.
  const std::string folder = fs::path(options.log_dir).lexically_normal().filename().string().empty()
                                 ? fs::path(options.log_dir).lexically_normal().parent_path().filename().string()
                                 : fs::path(options.log_dir).lexically_normal().filename().string();
  // Names the source of a bad u<N>.
  const auto named = [](const std::string& where, const std::string& value) {
    try {
      return ControllerOfConfig(value);
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": " + e.what());
    }
  };
  const std::string from_folder = ControllerOfFolder(folder);
  const std::string from_config =
      log.config.controller.empty() ? "" : named(options.log_dir + "/config.txt: controller", log.config.controller);
  if (!from_config.empty() && !from_folder.empty() && from_config != from_folder && options.controller.empty())
    throw ConfigError(options.log_dir + ": config.txt names controller " + from_config + ", the folder name " +
                      from_folder + "; say which with --controller");
  if (!options.controller.empty()) {
    r.controller = named("--controller", options.controller);
    r.controller_source = "--controller";
  } else if (!from_config.empty()) {
    r.controller = from_config;
    r.controller_source = "config.txt";
  } else if (!from_folder.empty()) {
    r.controller = from_folder;
    r.controller_source = "folder name";
  } else {
    throw ConfigError(options.log_dir + ": no controller: config.txt has no `controller` key and the folder name no u<N>; "
                      "say which with --controller");
  }

  ExperimentConfig e = LoadExperiment(ModelPath(options.scenario));
  BilateralConfig bc = MakeBilateralConfig(e, r.controller);
  bc.parameters_dir = options.parameters_dir;
  sim::SceneConfig scene = LoadScene(ModelPath(e.scene));
  r.seed = log.config.sim_seed ? *log.config.sim_seed : scene.seed;
  r.seed_source = log.config.sim_seed ? "config.txt sim_seed" : "the scene file";
  scene.seed = r.seed;
  const double rate = 1.0 / scene.control_period;
  if (std::abs(rate - log.config.rate) > 1e-6 * rate)
    throw ConfigError(options.log_dir + "/config.txt: rate: expected the scene's " + FormatNumber(rate) + " Hz, found " +
                      FormatNumber(log.config.rate));
  for (auto& arm : scene.arms) {
    if (arm.name == "follower") {
      if (arm.q_initial.size() != log.config.dof)
        throw ConfigError(options.log_dir + "/config.txt: dof: the follower of " + e.scene + " has " +
                          std::to_string(arm.q_initial.size()) + " joints, the log " + std::to_string(log.config.dof));
      arm.q_initial = log.config.sync_pose.size() ? log.config.sync_pose : JointVector(log.q_follower().row(0).transpose());
    } else if (arm.name == "leader" && arm.q_initial.size() == log.config.dof) {
      arm.q_initial = log.q_leader().row(0).transpose();
    }
  }
  // What the log says about the controller and what the replayed follower runs.
  const PidGains& cp = bc.follower.gains;
  const auto differs = [](const JointVector& a, const JointVector& b) {
    return a.size() && (a.size() != b.size() || (a - b).cwiseAbs().maxCoeff() > 1e-9 * (1 + b.cwiseAbs().maxCoeff()));
  };
  for (const auto& [name, logged, used] : {std::tuple{"kp", &log.config.kp, &cp.kp}, std::tuple{"ki", &log.config.ki, &cp.ki},
                                           std::tuple{"kd", &log.config.kd, &cp.kd}})
    if (differs(*logged, *used))
      r.notes.push_back(std::string("config.txt ") + name + " " + Gains(*logged) + " differs from the replayed follower's " +
                        Gains(*used) + " (" + options.scenario + "); the replay runs the scenario's");
  if (std::isfinite(log.config.force_gain) && std::abs(log.config.force_gain - bc.follower.force_gain) > 1e-12)
    r.notes.push_back("config.txt force_gain " + Num(log.config.force_gain) + " differs from the replayed follower's " +
                      Num(bc.follower.force_gain) + "; the replay runs the scenario's");

  sim::World world(scene);
  LoggedArm player(log, world.arm("leader").plant().velocity_cutoff, world.control_period());
  LoggedLeader leader(log, bc.leader.estimator.acceleration, world.control_period());
  Bilateral system(world, bc, LoopArm{"leader", &player, &leader});
  if (system.model(1).dof() != log.config.dof)
    throw ConfigError(options.log_dir + "/config.txt: dof: expected the follower model's " +
                      std::to_string(system.model(1).dof()) + ", found " + std::to_string(log.config.dof));

  // Contact is known only after the run (the rule compares the logged estimate with the
  // simulated one); the hooks record zeros and the flags are filled in below.
  std::vector<char> contact(log.rows(), 0);
  r.trace = MakeReplayTrace(log.config.dof, static_cast<std::size_t>(log.rows()), static_cast<double>(log.rows()) / log.config.rate);
  ReplayHooks hooks(world, player, log, contact, r.trace);
  const std::uint64_t every = static_cast<std::uint64_t>(std::lround(5.0 * log.config.rate));
  system.loop().Run(static_cast<std::uint64_t>(log.rows()), &hooks,
                    [&](std::uint64_t done) {
                      if (progress)
                        progress(static_cast<double>(done) / log.rows(),
                                 "t = " + Num(done / log.config.rate, 1, 'f') + " of " + Num(log.rows() / log.config.rate, 1, 'f') + " s");
                    },
                    every);
  r.faults = static_cast<int>(system.loop().faulted_cycles());
  r.fault_description = system.loop().DescribeFirstFault();
  // What the logged follower felt beyond what the simulated one, in free space, estimates for
  // the same motion: the inertia the model is not fed ((1 - alpha) M ddq) and the model's own
  // errors cancel, the environment's torque remains.
  const Eigen::MatrixXd logged = r.trace.Values("ext_f_log"), simulated = r.trace.Values("ext_f_sim");
  const Eigen::MatrixXd heard = r.trace.Values("compared");
  Eigen::MatrixXd residual = Eigen::MatrixXd::Zero(logged.rows(), logged.cols());
  for (Eigen::Index k = 0; k < logged.rows(); ++k)
    if (heard(k, 0) > 0.5) residual.row(k) = logged.row(k) - simulated.row(k);
  r.segments = ContactSegments(residual, log.config.rate, options.contact_threshold, options.contact_min_time,
                               options.contact_margin);
  const int contact_channel = r.trace.Index("contact");
  for (const ReplaySegment& s : r.segments)
    if (s.contact)
      for (int k = s.begin; k < s.end && k < static_cast<int>(r.trace.rows()); ++k) {
        contact[k] = 1;
        r.trace.SetAt(contact_channel, static_cast<std::size_t>(k), 0, 1.0);
      }
  r.free = Compare(r.trace, contact, false, log.config.dof);
  r.contact = Compare(r.trace, contact, true, log.config.dof);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

json ReplayMetrics(const ReplayResult& r) {
  json j;
  j["log"] = r.log.dir;
  j["rows"] = r.log.rows();
  j["duration_s"] = r.log.rows() / r.log.config.rate;
  j["rate_hz"] = r.log.config.rate;
  j["controller"] = r.controller;
  j["controller_source"] = r.controller_source;
  j["scenario"] = r.options.scenario;
  j["seed"] = r.seed;
  j["seed_source"] = r.seed_source;
  j["contact_rule"] = {{"threshold_nm", r.options.contact_threshold},
                       {"min_time_s", r.options.contact_min_time},
                       {"margin_s", r.options.contact_margin}};
  j["segments"] = json::array();
  for (const ReplaySegment& s : r.segments)
    j["segments"].push_back({{"begin_s", r.log.t(s.begin) - r.log.t(0)},
                             {"end_s", (s.end < r.log.rows() ? r.log.t(s.end) : r.log.t(s.end - 1) + 1.0 / r.log.config.rate) - r.log.t(0)},
                             {"contact", s.contact}});
  j["free_motion"] = ErrorsJson(r.free);
  j["contact"] = ErrorsJson(r.contact);
  j["faults"] = r.faults;
  j["fault"] = r.fault_description;
  // Only the follower is simulated; the logged leader's saturation is not known.
  const SaturationTime sat = Saturation(r.trace.Values("sat_f"), 1.0 / r.log.config.rate);
  j["saturation"] = SaturationJson(Eigen::VectorXd(), Eigen::VectorXd(), sat.fraction, sat.seconds);
  j["notes"] = r.notes;
  j["wall_s"] = r.wall_seconds;
  return j;
}

std::string WriteReplayReport(const std::string& out, const ReplayResult& r) {
  fs::create_directories(out);
  const fs::path d(out);
  WriteCsv(r.trace, (d / "replay.csv").string());
  const json m = ReplayMetrics(r);
  WriteFileAtomically((d / "metrics.json").string(), m.dump(2) + "\n");
  const std::string note = RunPlotScript("plot_replay.py", {(d / "replay.csv").string(), (d / "replay.png").string()});
  const int n = r.log.config.dof;
  std::ostringstream md;
  md << "# Replay of a logged bilateral run\n\n"
     << "Log `" << r.log.dir << "`: " << r.log.rows() << " rows, " << Num(r.log.rows() / r.log.config.rate, 4) << " s at "
     << Num(r.log.config.rate) << " Hz (the leader's side). The simulated follower (MuJoCo, the project's plant, free "
     << "space) ran **" << r.controller << "** (from " << r.controller_source << ") with the settings of `" << r.options.scenario
     << "`, plant seed " << r.seed << " (" << r.seed_source << "); the leader was played from the log: its q, the "
     << "velocity and acceleration its own side would have computed from it, and its logged external-torque estimate.\n\n"
     << "Compared: the logged follower q (the leader's `desired`, as received) against the simulated follower's q as the "
     << "played leader received it over the same link.\n\n"
     << "Contact rule: a row is loaded when the follower's logged estimate exceeds the simulated follower's (in free "
        "space, for the same motion) by more than " << Num(r.options.contact_threshold)
     << " N m at any joint; a loaded run of at least " << Num(r.options.contact_min_time) << " s is a contact, widened by "
     << Num(r.options.contact_margin) << " s on both sides. " << r.free.rows << " rows compared in free motion, "
     << r.contact.rows << " in contact.\n\n";
  const auto table = [&](const ReplayErrors& e, const std::string& title) {
    md << "## " << title << " (" << e.rows << " rows)\n\n| | ";
    for (int j = 0; j < n; ++j) md << "J" << j + 1 << " | ";
    md << "\n|---|";
    for (int j = 0; j < n; ++j) md << "---|";
    md << "\n| q error RMS [mrad] | " << Nums(1e3 * e.q_rms, 3, 'g', " | ") << " |\n"
       << "| q error max [mrad] | " << Nums(1e3 * e.q_max, 3, 'g', " | ") << " |\n"
       << "| estimate error RMS [N m] | " << Nums(e.ext_rms, 3, 'g', " | ") << " |\n"
       << "| estimate error max [N m] | " << Nums(e.ext_max, 3, 'g', " | ") << " |\n"
       << "| logged estimate RMS [N m] | " << Nums(e.ext_logged_rms, 3, 'g', " | ") << " |\n\n";
  };
  table(r.free, "Free motion");
  if (r.contact.rows > 0) {
    md << "**Contact segments, flagged:** the simulated follower is in free space, so over these rows it cannot follow "
          "a logged follower that pushed on something; the numbers say how much the contact changed the run, not how "
          "good the plant is.\n\n";
    table(r.contact, "Contact (flagged)");
  }
  int contacts = 0;
  for (const ReplaySegment& s : r.segments) contacts += s.contact;
  md << "Segments: " << r.segments.size() << " (" << contacts << " contact)";
  int listed = 0;
  for (const ReplaySegment& s : r.segments) {
    if (!s.contact || ++listed > 20) continue;
    md << (listed == 1 ? ": " : ", ") << Num(r.log.t(s.begin) - r.log.t(0), 2, 'f') << "-"
       << Num(r.log.t(s.end - 1) - r.log.t(0), 2, 'f') << " s";
  }
  md << ".\n\n";
  md << "Follower faults: " << r.faults << (r.fault_description.empty() ? "" : " (" + r.fault_description + ")") << ".\n\n";
  if (!r.notes.empty()) {
    md << "Notes:\n\n";
    for (const auto& s : r.notes) md << "- " << s << "\n";
    md << "\n";
  }
  if (note.empty())
    md << "![replay](replay.png)\n\n";
  else
    md << "(No figure: " << note << ")\n\n";
  const std::string saturated = SaturatedJoints(m["saturation"], kSaturationReportFraction);
  if (!saturated.empty())
    md << "Torque of the simulated follower at the supervisor's limit for more than " << Num(100 * kSaturationReportFraction)
       << " % of the replay: " << saturated << ".\n\n";
  md << "Trace `replay.csv`, columns:\n\n" << DescribeChannels(r.trace) << "\n";
  WriteFileAtomically((d / "report.md").string(), md.str());
  return note;
}

}  // namespace s4c::scenarios
