// The door study over every controller: logs, metrics.json, report.md, figures.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/sim/video_writer.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string F(double v, const char* format = "%.3g") {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof(b), std::fabs(v) >= 100 ? "%.0f" : format, v);
  return b;
}

json ToJson(const JointVector& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(std::isfinite(v(i)) ? json(v(i)) : json(nullptr));
  return a;
}

// Mean of the headline joints J2 and J4 (the paper reports those).
double Headline(const JointVector& v) { return v.size() < 4 ? std::nan("") : 0.5 * (v(1) + v(3)); }

}  // namespace

DoorStudyResult RunDoorStudy(const DoorStudyConfig& config, const std::string& out, bool render,
                             const std::function<void(int, int, const std::string&)>& progress) {
  DoorStudyResult r;
  const auto start = std::chrono::steady_clock::now();
  const fs::path trials = fs::path(out) / "trials";
  fs::create_directories(trials);
  DoorRenderRequest request;
  if (render) {
    request.out_dir = (fs::path(out) / "renders").string();
    request.video = sim::VideoWriter::Available();
    if (!request.video) r.render_note = "ffmpeg not found: PNG key frames only, no videos";
  }
  int done = 0;
  for (const auto& c : config.settings.controllers) {
    if (progress) progress(done, static_cast<int>(config.settings.controllers.size()), c);
    const DoorLog log = RunDoorTrial(config, c, request);
    log.WriteCsv((trials / (c + ".csv")).string());
    r.metrics.push_back(ScoreDoor(config, log));
    for (const auto& [event, file] : log.key_frames) r.key_frame_files.push_back(fs::relative(file, out).string());
    if (!log.video.empty()) r.key_frame_files.push_back(fs::relative(log.video, out).string());
    r.simulated_seconds += log.t.empty() ? 0.0 : log.t.back();
    r.door = log.door;
    ++done;
  }
  if (progress) progress(done, done, "");
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string WriteDoorReport(const std::string& out, const DoorStudyConfig& c, const DoorStudyResult& r) {
  fs::create_directories(out);
  json j;
  j["file"] = c.file;
  j["wall_seconds"] = r.wall_seconds;
  j["open_angle"] = c.open_angle;
  j["contact_threshold"] = c.contact_threshold;
  for (const auto& m : r.metrics) {
    json& jm = j["controllers"][m.controller];
    jm["tracking_free"] = ToJson(m.tracking_free);
    jm["tracking_contact"] = ToJson(m.tracking_contact);
    jm["force_tracking_contact"] = ToJson(m.force_tracking_contact);
    jm["estimation_contact"] = ToJson(m.estimation_contact);
    jm["estimation_body"] = ToJson(m.estimation_body);
    auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    jm["time_to_unlatch"] = num(m.time_to_unlatch);
    jm["time_to_open"] = num(m.time_to_open);
    jm["max_door_angle"] = m.max_door_angle;
    jm["peak_contact_force"] = m.peak_contact_force;
    jm["peak_hand_force"] = m.peak_hand_force;
    jm["operator_work"] = m.operator_work;
    jm["contact_time"] = {{"upper_arm", m.contact_time[0]}, {"forearm", m.contact_time[1]},
                          {"end_effector", m.contact_time[2]}, {"base", m.contact_time[3]}, {"any", m.contact_time_any}};
    jm["faults"] = m.faults;
    jm["trial_csv"] = "trials/" + m.controller + ".csv";
  }

  std::ostringstream md;
  md << "# Door opening\n\n"
     << "The operator model pulls the leader's handle along the plan of `" << c.file << "`; the follower presses the "
     << "lever handle, pushes the door and sweeps its forearm through the doorway. One run of " << F(c.duration)
     << " s per controller, Cf = " << F(c.settings.bilateral.leader.force_gain) << ", alpha = " << F(c.settings.bilateral.leader.estimator.acceleration_scale) << ".\n\n"
     << "- Door (`" << c.scene << "`): " << r.door << ".\n"
     << "- Operator: Cartesian spring-damper hand, K = " << F(c.hand.stiffness) << " N/m, D = " << F(c.hand.damping)
     << " N s/m (a human arm stiffened for manipulation: Burdet et al. 2001, Mussa-Ivaldi et al. 1985; damping after "
        "Tsuji et al. 1995), on the leader's `"
     << c.hand.hand_link << "`; waypoints:";
  for (const auto& w : c.hand.waypoints) md << " " << w.name;
  md << ".\n- Contact: a follower link with more than " << F(c.contact_threshold)
     << " N of normal force (the sim's contacts). Free motion: no link in contact. Joints 2 and 4 are the headline "
        "joints; `J2/J4` cells give their mean.\n\n";

  md << "## Task outcome\n\n| controller | unlatched at [s] | open (" << F(c.open_angle) << " rad) at [s] | max angle [rad] | "
        "peak contact force [N] | peak hand force [N] | operator work [J] | contact: end effector / forearm / upper arm [s] | faults |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  bool all_open = true;
  for (const auto& m : r.metrics) {
    all_open = all_open && m.opened();
    md << "| " << m.controller << " | " << F(m.time_to_unlatch) << " | " << (m.opened() ? F(m.time_to_open) : "**never**")
       << " | " << F(m.max_door_angle) << " | " << F(m.peak_contact_force) << " | " << F(m.peak_hand_force) << " | "
       << F(m.operator_work) << " | " << F(m.contact_time[2]) << " / " << F(m.contact_time[1]) << " / "
       << F(m.contact_time[0]) << " | " << m.faults << " |\n";
  }
  md << "\n" << (all_open ? "The door opens under every controller." : "**The door does not open under every controller.**")
     << "\n\n![door angle](door_angle.png)\n\n";

  struct Table {
    const char* title;
    JointVector DoorMetrics::*field;
  };
  const Table tables[] = {{"Position tracking NRMSE(q_f, q_l) in free motion [%]", &DoorMetrics::tracking_free},
                          {"Position tracking NRMSE(q_f, q_l) in contact [%]", &DoorMetrics::tracking_contact},
                          {"Force tracking NRMSE(tau_e_hat, tau_h_hat) in contact [%]", &DoorMetrics::force_tracking_contact},
                          {"Follower estimation NRMSE(tau_e_hat, exact contact torque) in contact [%]", &DoorMetrics::estimation_contact},
                          {"The same while the forearm or upper arm touches [%]", &DoorMetrics::estimation_body}};
  std::string best[3];
  for (int t = 0; t < 5; ++t) {
    md << "## " << tables[t].title << "\n\n| controller | J1 | J2 | J3 | J4 | J2/J4 |\n|---|---|---|---|---|---|\n";
    double lowest = INFINITY;
    for (const auto& m : r.metrics) {
      const JointVector& v = m.*tables[t].field;
      md << "| " << m.controller << " |";
      for (int k = 0; k < 4; ++k) md << " " << F(v(k)) << " |";
      md << " " << F(Headline(v)) << " |\n";
      if (t < 3 && m.faults == 0 && Headline(v) < lowest) lowest = Headline(v), best[t] = m.controller;
    }
    md << "\n";
    if (t < 3) md << "Best (J2/J4, runs without a fault): **" << (best[t].empty() ? "none" : best[t]) << "**.\n\n";
  }
  // Whole-body contact seen by the estimate: every run has forearm or upper-arm contact and the
  // follower's estimate follows the exact contact torques there.
  bool body_seen = true;
  double worst_body = 0, least_body_time = INFINITY;
  for (const auto& m : r.metrics) {
    const double t = m.contact_time[static_cast<int>(BodyPart::kForearm)] + m.contact_time[static_cast<int>(BodyPart::kUpperArm)];
    least_body_time = std::min(least_body_time, t);
    worst_body = std::max(worst_body, Headline(m.estimation_body));
    body_seen = body_seen && t > 0.5 && Headline(m.estimation_body) < 25.0;
  }
  md << "## Against the paper\n\n"
     << "| the paper's finding | sim | agrees |\n|---|---|---|\n"
     << "| the door opens under every controller | " << (all_open ? "opens under every controller" : "does not open under every controller")
     << " | " << (all_open ? "yes" : "**no**") << " |\n"
     << "| contact along the follower's links shows in the sensorless estimate | forearm or upper arm in contact for at least "
     << F(least_body_time) << " s in every run; estimation NRMSE there at most " << F(worst_body) << " % (J2/J4) | "
     << (body_seen ? "yes" : "**no**") << " |\n"
     << "| 4c-DC tracks position best, in free motion and in contact | best: " << best[0] << " (free), " << best[1]
     << " (contact) | " << (best[0] == "4c-DC" && best[1] == "4c-DC" ? "yes" : "**no**") << " |\n"
     << "| 4c-DC tracks force best in contact | best: " << best[2] << " | " << (best[2] == "4c-DC" ? "yes" : "**no**")
     << " |\n\nOne run per controller: the ordering is not tested for significance here (the transparency evaluation "
        "does that over six trials).\n\n";

  md << "## Per controller\n\nJoint positions and external torques of both arms over time, contact shaded; key frames "
        "at the approach, the latch's release (handle), the first forearm or upper-arm contact, the door open, and the end.\n\n";
  for (const auto& m : r.metrics) {
    md << "### " << m.controller << "\n\n![" << m.controller << "](door_" << m.controller << ".png)\n\n";
    if (!m.fault_description.empty()) md << "First fault: " << m.fault_description << "\n\n";
    std::string frames;
    for (const auto& f : r.key_frame_files)
      if (f.find("renders/" + m.controller + "_") == 0 && f.size() > 4 && f.substr(f.size() - 4) == ".png")
        frames += "![" + f + "](" + f + ") ";
      else if (f == "renders/" + m.controller + ".mp4")
        md << "Video: [" << f << "](" << f << ")\n\n";
    if (!frames.empty()) md << frames << "\n\n";
  }
  if (!r.render_note.empty()) md << "Note: " << r.render_note << ".\n\n";
  md << "Wall time: " << F(r.wall_seconds) << " s for " << F(r.simulated_seconds) << " simulated seconds.\n";
  std::ofstream(fs::path(out) / "metrics.json") << j.dump(1) << "\n";
  std::ofstream(fs::path(out) / "report.md") << md.str();

  return RunPlotScript("plot_door.py", {out});
}

}  // namespace s4c::scenarios
