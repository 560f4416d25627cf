// The door study over every controller: logs, metrics.json, and report.md rendered from it.

#include <s4c/controller/io/atomic_file.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/settings.h>
#include <s4c/sim/video_writer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Mean of the headline joints J2 and J4 (the paper reports those).
double Headline(const JointVector& v) { return v.size() < 4 ? std::nan("") : 0.5 * (v(1) + v(3)); }

struct Table {
  const char* key;
  const char* title;
  JointVector DoorMetrics::*field;
  bool ranked;  // a "best" is named
};
const Table kTables[] = {
    {"tracking_free", "Position tracking NRMSE(q_f, q_l) in free motion [%]", &DoorMetrics::tracking_free, true},
    {"tracking_contact", "Position tracking NRMSE(q_f, q_l) in contact [%]", &DoorMetrics::tracking_contact, true},
    {"force_tracking_contact", "Force tracking NRMSE(tau_e_hat, tau_h_hat) in contact [%]", &DoorMetrics::force_tracking_contact, true},
    {"force_tracking_free", "Force tracking NRMSE(tau_e_hat, tau_h_hat) in free motion [%]", &DoorMetrics::force_tracking_free, true},
    {"estimation_contact", "Follower estimation NRMSE(tau_e_hat, exact contact torque) in contact [%]", &DoorMetrics::estimation_contact, false},
    {"estimation_body", "The same while the forearm or upper arm touches [%]", &DoorMetrics::estimation_body, false}};

}  // namespace

DoorStudyResult RunDoorStudy(const DoorStudyConfig& config, const std::string& out, bool render,
                             const std::function<void(double, const std::string&)>& progress, const Parallel& parallel) {
  DoorStudyResult r;
  r.render = render;
  const auto start = std::chrono::steady_clock::now();
  const fs::path trials = fs::path(out) / "trials";
  fs::create_directories(trials);
  DoorRenderRequest request;
  if (render) {
    request.out_dir = (fs::path(out) / "renders").string();
    request.video = sim::VideoWriter::Available();
    if (!request.video) r.render_note = "ffmpeg not found: PNG key frames only, no videos";
  }
  const std::vector<std::string>& controllers = config.settings.controllers;
  const int total = static_cast<int>(controllers.size());
  const std::vector<int> selected = ShardJobs(total, parallel.shard);
  std::vector<DoorLog> runs(controllers.size());  // the log itself is dropped once written and scored
  std::vector<DoorMetrics> metrics(controllers.size());
  std::vector<double> end_times(controllers.size());
  // Progress from inside each run, as it goes, and at its end: the share of the simulated time
  // done over every run, one line at a time whichever worker reports.
  std::mutex progress_mutex;
  std::vector<double> fraction(controllers.size(), 0.0);
  auto report = [&](int i, double f, const std::string& label) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    fraction[static_cast<size_t>(i)] = f;
    double sum = 0;
    for (const int k : selected) sum += fraction[static_cast<size_t>(k)];
    progress(sum / static_cast<double>(std::max<size_t>(1, selected.size())), label);
  };
  RunJobs(controllers, selected, parallel.workers, [&](int i) {
    const std::string& c = controllers[static_cast<size_t>(i)];
    DoorLog log = RunDoorTrial(config, c, request, [&, i](double f) {
      report(i, f, c + ", t = " + std::to_string(static_cast<int>(f * config.duration)) + " s");
    });
    log.WriteCsv((trials / (c + ".csv")).string());
    metrics[static_cast<size_t>(i)] = ScoreDoor(config, log);
    end_times[static_cast<size_t>(i)] = log.end_time();
    log.log = Log();
    runs[static_cast<size_t>(i)] = std::move(log);
  }, [&](int, int, const std::string& name) {
    const auto at = std::find(controllers.begin(), controllers.end(), name.substr(0, name.find(": FAILED")));
    report(at == controllers.end() ? 0 : static_cast<int>(at - controllers.begin()), 1.0, name);
  });
  for (const int i : selected) {
    const std::string& c = controllers[static_cast<size_t>(i)];
    const DoorLog& log = runs[static_cast<size_t>(i)];
    r.metrics.push_back(metrics[static_cast<size_t>(i)]);
    for (const auto& [event, file] : log.key_frames) r.key_frames.push_back({c, event, fs::relative(file, out).string()});
    if (!log.video.empty()) r.videos[c] = fs::relative(log.video, out).string();
    if (render) r.render_stats[c] = log.render_stats;
    r.simulated_seconds += end_times[static_cast<size_t>(i)];
    r.door = log.door;
  }
  if (progress) progress(1.0, "done");
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

json DoorStudyMetrics(const DoorStudyConfig& c, const DoorStudyResult& r) {
  json j;
  j["file"] = c.file;
  j["wall_seconds"] = r.wall_seconds;
  j["simulated_seconds"] = r.simulated_seconds;
  j["open_angle"] = c.open_angle;
  j["contact_threshold"] = c.contact_threshold;
  j["body_contact_min_time"] = kBodyContactMinTime;
  j["duration"] = c.duration;
  j["scene"] = c.scene;
  j["door"] = r.door;
  j["settings"] = SettingsJson(c.settings);
  j["settings"].erase("kind");
  j["hand"] = {{"stiffness", c.hand.stiffness},
               {"damping", c.hand.damping},
               {"mass", c.hand.mass},
               {"weight_supported", c.hand.weight_supported},
               {"rotational_stiffness", c.hand.rotational_stiffness},
               {"rotational_damping", c.hand.rotational_damping},
               {"hand_link", c.hand.hand_link},
               {"waypoints", json::array()}};
  for (const auto& w : c.hand.waypoints) j["hand"]["waypoints"].push_back(w.name);
  j["render"] = r.render;
  j["render_note"] = r.render_note;
  j["key_frames"] = json::array();
  for (const auto& k : r.key_frames) j["key_frames"].push_back({{"controller", k.controller}, {"event", k.event}, {"file", k.file}});
  j["videos"] = r.videos;
  for (const auto& [controller, s] : r.render_stats) {
    // Seconds of the render worker's thread, and of the simulation's waiting for it.
    j["render_times"][controller] = {{"stills", s.stills},
                                     {"video_frames", s.video_frames},
                                     {"kinematics", s.kinematics},
                                     {"scene", s.renderer.scene},
                                     {"draw", s.renderer.draw},
                                     {"read", s.renderer.read},
                                     {"png", s.png},
                                     {"video", s.video},
                                     {"queue_full_waits", s.waits},
                                     {"queue_full_seconds", s.waited}};
  }
  for (const auto& m : r.metrics) {
    json& jm = j["controllers"][m.controller];
    for (const Table& t : kTables) {
      jm[t.key] = JsonArray(m.*t.field);
      jm["headline"][t.key] = JsonNumber(Headline(m.*t.field));
    }
    jm["time_to_unlatch"] = JsonNumber(m.time_to_unlatch);
    jm["time_to_open"] = JsonNumber(m.time_to_open);
    jm["opened"] = m.opened();
    jm["max_door_angle"] = m.max_door_angle;
    jm["peak_contact_force"] = m.peak_contact_force;
    jm["peak_hand_force"] = m.peak_hand_force;
    jm["operator_work"] = m.operator_work;
    jm["contact_time"] = {{"upper_arm", m.contact_time[0]}, {"forearm", m.contact_time[1]},
                          {"end_effector", m.contact_time[2]}, {"base", m.contact_time[3]}, {"any", m.contact_time_any}};
    const double body = m.contact_time[static_cast<int>(BodyPart::kForearm)] + m.contact_time[static_cast<int>(BodyPart::kUpperArm)];
    jm["body_contact_time"] = body;
    jm["body_contact"] = body >= kBodyContactMinTime;
    jm["faults"] = m.faults;
    if (!m.fault_description.empty()) jm["fault_description"] = m.fault_description;
    jm["channel"] = {{"min_energy", JsonNumber(m.channel_min_energy)},
                     {"observed_min", {JsonNumber(m.observed_min[0]), JsonNumber(m.observed_min[1])}},
                     {"dissipated", {JsonNumber(m.dissipated[0]), JsonNumber(m.dissipated[1])}},
                     {"damping_fraction", {JsonNumber(m.damping_fraction[0]), JsonNumber(m.damping_fraction[1])}}};
    jm["saturation"] = SaturationJson(m.saturation[0].fraction, m.saturation[0].seconds, m.saturation[1].fraction,
                                      m.saturation[1].seconds);
    jm["trial_csv"] = "trials/" + m.controller + ".csv";
  }
  // The lowest J2/J4 mean of each ranked table, over the runs without a fault.
  for (const Table& t : kTables) {
    if (!t.ranked) continue;
    std::string best;
    double lowest = INFINITY;
    for (const auto& m : r.metrics)
      if (m.faults == 0 && Headline(m.*t.field) < lowest) lowest = Headline(m.*t.field), best = m.controller;
    j["best"][t.key] = best;
  }
  return j;
}

std::string DoorOutcomeMarkdown(const json& j) {
  std::vector<std::string> controllers;
  for (const auto& c : j["settings"].value("controllers", json::array())) controllers.push_back(c.get<std::string>());
  std::ostringstream md;
  md << "| controller | unlatched at [s] | open (" << Num(JsonDouble(j, "open_angle"))
     << " rad) at [s] | max angle [rad] | peak contact force [N] | peak hand force [N] | operator work [J] | contact: "
        "end effector / forearm / upper arm [s] | channel energy, lowest [J] | faults |\n|---|---|---|---|---|---|---|---|---|---|\n";
  bool all_open = true;
  for (const auto& c : controllers) {
    const json& m = j["controllers"][c];
    const bool opened = m.value("opened", false);
    all_open = all_open && opened;
    const json& ct = m["contact_time"];
    md << "| " << c << " | " << Num(JsonDouble(m, "time_to_unlatch")) << " | "
       << (opened ? Num(JsonDouble(m, "time_to_open")) : "**never**") << " | " << Num(JsonDouble(m, "max_door_angle"))
       << " | " << Num(JsonDouble(m, "peak_contact_force")) << " | " << Num(JsonDouble(m, "peak_hand_force")) << " | "
       << Num(JsonDouble(m, "operator_work")) << " | " << Num(JsonDouble(ct, "end_effector")) << " / "
       << Num(JsonDouble(ct, "forearm")) << " / " << Num(JsonDouble(ct, "upper_arm")) << " | "
       << Num(JsonDouble(m.value("channel", json::object()), "min_energy"), 4) << " | " << m.value("faults", 0) << " |\n";
  }
  md << "\n" << (all_open ? "The door opens under every controller." : "**The door does not open under every controller.**")
     << " Channel energy: the lowest energy the bilateral channel had absorbed over the run, from the passivity "
        "observer at both ports (docs/delay.md); below zero the channel generated energy.\n\n";
  std::string saturated;
  for (const auto& c : controllers) {
    const std::string joints = SaturatedJoints(j["controllers"][c].value("saturation", json::object()), kSaturationReportFraction);
    if (!joints.empty()) saturated += "- " + c + ": " + joints + "\n";
  }
  if (!saturated.empty())
    md << "Torque at the supervisor's limit for more than " << Num(100 * kSaturationReportFraction)
       << " % of the run (the drive's effort limit; the law is not what runs there):\n\n" << saturated << "\n";
  return md.str();
}

std::string DoorReport(const json& j, const PaperClaims& paper, bool plots) {
  std::vector<std::string> controllers;
  for (const auto& c : j["settings"].value("controllers", json::array())) controllers.push_back(c.get<std::string>());
  const json& s = j["settings"];
  const json& hand = j["hand"];
  std::ostringstream md;
  md << "# Door opening\n\n"
     << "The operator model pulls the leader's handle along the plan of `" << j.value("file", "") << "`; the follower "
     << "presses the lever handle, pushes the door and sweeps its forearm through the doorway. One run of "
     << Num(JsonDouble(j, "duration")) << " s per controller, Cf = " << Num(JsonDouble(s, "force_gain"))
     << ", alpha = " << Num(JsonDouble(s, "acceleration_scale")) << ". Rendered from `metrics.json`.\n\n"
     << "- Door (`" << j.value("scene", "") << "`): " << j.value("door", "") << ".\n"
     << "- Operator: a hand of " << Num(JsonDouble(hand, "mass")) << " kg on the leader's `" << hand.value("hand_link", "")
     << "` (its weight " << (hand.value("weight_supported", true) ? "held up by the operator" : "resting on the tool")
     << "), pulled by the arm's endpoint spring-damper K = " << Num(JsonDouble(hand, "stiffness")) << " N/m, D = "
     << Num(JsonDouble(hand, "damping"))
     << " N s/m (a human arm stiffened for manipulation: Burdet et al. 2001, Mussa-Ivaldi et al. 1985; damping after "
        "Tsuji et al. 1995), the wrist holding the grasp's orientation with "
     << Num(JsonDouble(hand, "rotational_stiffness")) << " N m/rad, " << Num(JsonDouble(hand, "rotational_damping"))
     << " N m s/rad; waypoints:";
  for (const auto& w : hand["waypoints"]) md << " " << w.get<std::string>();
  md << ".\n- Contact: a follower link with more than " << Num(JsonDouble(j, "contact_threshold"))
     << " N of normal force (the sim's contacts). Free motion: no link in contact. Joints 2 and 4 are the headline "
        "joints; `J2/J4` cells give their mean.\n\n";

  md << "## Task outcome\n\n" << DoorOutcomeMarkdown(j);
  if (plots) md << "![door angle](door_angle.png)\n\n";

  for (const Table& t : kTables) {
    md << "## " << t.title << "\n\n| controller | J1 | J2 | J3 | J4 | J2/J4 |\n|---|---|---|---|---|---|\n";
    for (const auto& c : controllers) {
      const json& m = j["controllers"][c];
      md << "| " << c << " |";
      for (size_t k = 0; k < 4; ++k) md << " " << Num(JsonDouble(m[t.key], k)) << " |";
      md << " " << Num(JsonDouble(m["headline"], t.key)) << " |\n";
    }
    md << "\n";
    if (t.ranked) {
      const std::string best = j["best"].value(t.key, "");
      md << "Best (J2/J4, runs without a fault): **" << (best.empty() ? "none" : best) << "**.\n\n";
    }
  }
  ResultsData data;
  data.door = j;
  md << "## Against the paper\n\n"
     << ClaimsMarkdown(ClaimsJson(CheckClaims(paper, data)), {"door"}, false)
     << "\nOne run per controller: the ordering is not tested for significance here (the transparency evaluation "
        "does that over six trials).\n\n";

  md << "## Per controller\n\nJoint positions and external torques of both arms over time, contact shaded; key frames "
        "at the approach, the latch's release (handle), the first forearm or upper-arm contact, the door open, and the end.\n\n";
  const json& videos = j.value("videos", json::object());
  for (const auto& c : controllers) {
    const json& m = j["controllers"][c];
    md << "### " << c << "\n\n";
    if (plots) md << "![" << c << "](door_" << c << ".png)\n\n";
    if (m.contains("fault_description")) md << "First fault: " << m["fault_description"].get<std::string>() << "\n\n";
    if (videos.contains(c)) md << "Video: [" << videos[c].get<std::string>() << "](" << videos[c].get<std::string>() << ")\n\n";
    std::string frames;
    for (const auto& k : j["key_frames"])
      if (k.value("controller", "") == c) frames += "![" + k.value("event", "") + "](" + k.value("file", "") + ") ";
    if (!frames.empty()) md << frames << "\n\n";
  }
  if (!j.value("render", false)) md << "Renders were off for this run (`--no-render`): no key frames or videos.\n\n";
  if (!j.value("render_note", "").empty()) md << "Note: " << j.value("render_note", "") << ".\n\n";
  if (j.contains("render_times")) {
    // Per frame on the render worker's thread, summed over the controllers.
    double frames = 0, scene = 0, draw = 0, read = 0, png = 0, video = 0, waited = 0;
    int stills = 0, video_frames = 0, waits = 0;
    for (const auto& [c, t] : j["render_times"].items()) {
      (void)c;
      stills += t.value("stills", 0);
      video_frames += t.value("video_frames", 0);
      scene += t.value("kinematics", 0.0) + t.value("scene", 0.0);
      draw += t.value("draw", 0.0);
      read += t.value("read", 0.0);
      png += t.value("png", 0.0);
      video += t.value("video", 0.0);
      waits += t.value("queue_full_waits", 0);
      waited += t.value("queue_full_seconds", 0.0);
    }
    frames = stills + video_frames;
    if (frames > 0) {
      const auto ms = [&](double seconds) { return Num(1000 * seconds / frames, 3); };
      md << "Renders (on a worker thread beside the simulation): " << stills << " key frames and " << video_frames
         << " video frames, per frame " << ms(scene) << " ms building the scene, " << ms(draw) << " ms drawing, "
         << ms(read) << " ms reading back";
      if (stills > 0) md << ", " << Num(1000 * png / stills, 3) << " ms per PNG";
      if (video_frames > 0) md << ", " << Num(1000 * video / video_frames, 3) << " ms per frame into ffmpeg";
      md << "; the simulation waited " << Num(waited, 3) << " s in all for a full queue (" << waits << " times).\n\n";
    }
  }
  md << "Wall time: " << Num(JsonDouble(j, "wall_seconds")) << " s for " << Num(JsonDouble(j, "simulated_seconds"))
     << " simulated seconds.\n";
  return md.str();
}

std::string WriteDoorReport(const std::string& out, const DoorStudyConfig& c, const DoorStudyResult& r) {
  fs::create_directories(out);
  const json j = DoorStudyMetrics(c, r);
  WriteFileAtomically((fs::path(out) / "metrics.json").string(), j.dump(1) + "\n");
  const std::string note = RunPlotScript("plot_door.py", {out});
  WriteFileAtomically((fs::path(out) / "report.md").string(), DoorReport(j, LoadPaperClaims(), note.empty()));
  return note;
}

}  // namespace s4c::scenarios
