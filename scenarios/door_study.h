#pragma once
// The door-opening case study (the paper's Section IV-F). An operator model holds the leader's
// handle and pulls it along a task plan (approach, press the handle, push the door open, walk
// the arm through); the follower turns the door handle and pushes the panel with its end
// effector and then its forearm and upper arm. The operator feels the leader's force feedback,
// so a controller's transparency changes what happens.
//
// Operator: a Cartesian spring-damper hand, F = K (x_d - x) + D (v_d - v), on the leader's
// tool point, x_d moving from waypoint to waypoint with minimum-jerk profiles. The waypoints
// are positions of the follower's tool in the world frame of the scene (where the door is);
// they are mapped to the leader's workspace through the follower's inverse kinematics and the
// leader's forward kinematics, since the controllers couple the arms joint by joint.
//
// Scoring uses the sim's truth: contacts per link (upper arm, forearm, end effector), the exact
// contact torques on the follower, the hand's force on the leader.

#include <s4c/controller/run/log.h>
#include <s4c/scenarios/claims.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/sim/door.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace s4c::scenarios {

struct Waypoint {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< follower tool, world frame [m]
  double time = 2.0;  ///< to get there from the previous waypoint [s]
  double hold = 0.0;  ///< to stay there [s]
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("position", &position, kRequired);  // follower tool, world frame [m]
    a->Visit("time", &time, kRequired);          // [s] from the previous waypoint
    a->Visit("hold", &hold);                     // [s]
  }
};

struct OperatorConfig {
  /// Hand stiffness and damping at the endpoint, isotropic here: a human arm stiffened for
  /// manipulation, a few hundred to about 1000 N/m (Burdet et al. 2001, Nature 414; about
  /// 300 N/m relaxed: Mussa-Ivaldi, Hogan & Bizzi 1985, J Neurosci 5(10)), damping after Tsuji
  /// et al. 1995, Biol Cybern 72.
  double stiffness = 600.0;  ///< [N/m]
  double damping = 30.0;     ///< [N s/m]
  std::string hand_link = "wam_tool";  ///< leader link the hand holds
  std::string tool_link = "wam_tool";  ///< follower link the waypoints place
  std::vector<Waypoint> waypoints;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("stiffness", &stiffness);  // [N/m]
    a->Visit("damping", &damping);      // [N s/m]
    a->Visit("hand_link", &hand_link);
    a->Visit("tool_link", &tool_link);
    a->Visit("waypoints", &waypoints, kRequired);
  }
};

struct DoorRenderConfig {
  std::string camera = "door";        ///< key frames and the video
  std::vector<std::string> also;      ///< more cameras for the key frames only
  int width = 640, height = 480;
  double fps = 25.0;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("camera", &camera);
    a->Visit("also", &also);
    a->Visit("width", &width);    // [px], even
    a->Visit("height", &height);  // [px], even
    a->Visit("fps", &fps);        // of the video
  }
};

struct DoorStudyConfig {
  std::string file;  ///< the scenario file (for messages)
  std::string name = "door";
  std::string scene = "scenes/door.yaml";
  double duration = 24.0;  ///< per run [s]
  /// The start pose, the controllers to run, the seed, both arm sides and the link
  /// (settings.bilateral; ExperimentConfig::SerializeCommon); its other fields are unused.
  ExperimentConfig settings;
  sim::DoorConfig door;
  double open_angle = 0.35;       ///< "open": the door past this angle [rad]
  double contact_threshold = 1.0; ///< a link is in contact above this normal force [N]
  OperatorConfig hand;
  DoorRenderConfig render;

  /// A door scenario file (scenarios/door.yaml).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("scene", &scene);                   // scene file, relative to models/
    a->Visit("duration", &duration, kRequired);  // per run [s]
    settings.SerializeCommon(a);                 // start, controllers, seed, controller:, link:
    a->VisitBlock("door", [this](auto* b) {
      door.Serialize(b);                                  // the latch
      b->Visit("open_angle", &open_angle);                // [rad]
      b->Visit("contact_threshold", &contact_threshold);  // [N]
    });
    a->Visit("operator", &hand, kRequired);
    a->Visit("render", &render);
  }
  /// Throws FieldError naming the field (Document::Validate adds the file and line).
  void Validate() const;
};

/// Reads a door-study scenario file. Throws ConfigError naming the file, line and field.
DoorStudyConfig LoadDoorStudy(const std::string& path);

/// Link groups of the follower that the scoring tells apart.
enum class BodyPart { kUpperArm, kForearm, kEndEffector, kOther };
constexpr int kBodyParts = 4;
const char* ToString(BodyPart part);

/// One run: its log (MakeDoorLog's channels, one row per 2 ms cycle), the run loop's fault
/// bookkeeping, and what it rendered.
struct DoorLog {
  std::string controller;
  Log log;
  int faults = 0;
  std::string fault_description;
  std::vector<std::pair<std::string, std::string>> key_frames;  ///< (event, PNG file) written
  std::string video;                                             ///< MP4 written, if any
  std::string door;                                              ///< sim::Door::Describe()
  /// Simulated time of the last row [s] (0 for an empty log).
  double end_time() const { return log.rows() ? log.Value(log.Index("t"), log.rows() - 1) : 0.0; }
  void WriteCsv(const std::string& path) const { s4c::WriteCsv(log, path); }
};

/// The channels of a door log: t, q_l, q_f, tau_h_hat, tau_e_hat, tau_h_true, tau_e_true (as in
/// a trial log), door_angle, handle_angle, latched (1 while the bolt is out), contact (normal
/// force on the follower per body part: upper_arm, forearm, end_effector, base), hand_force,
/// hand_position, hand_target (world frame), phase (waypoint index), hand_power (F . v).
Log MakeDoorLog(std::size_t rows);

struct DoorMetrics {
  std::string controller;
  // Per joint, J1-J4.
  JointVector tracking_free, tracking_contact;  ///< NRMSE(q_f, q_l) [%] outside / during contact
  JointVector force_tracking_contact;           ///< NRMSE(tau_e_hat, tau_h_hat) during contact [%]
  JointVector force_tracking_free;              ///< the same outside contact [%]
  JointVector estimation_contact;               ///< NRMSE(tau_e_hat, tau_e_true) during contact [%]
  JointVector estimation_body;                  ///< the same while the forearm or upper arm touches [%]
  // Task outcome.
  double time_to_unlatch = NAN;  ///< [s], NaN if the latch never released
  double time_to_open = NAN;     ///< first time past open_angle [s], NaN if never
  double max_door_angle = 0;     ///< [rad]
  double peak_contact_force = 0; ///< largest total normal force on the follower [N]
  double operator_work = 0;      ///< integral of F . v of the hand [J]
  double peak_hand_force = 0;    ///< [N]
  std::array<double, kBodyParts> contact_time{};  ///< time each body part touched [s]
  double contact_time_any = 0;   ///< [s]
  int faults = 0;
  std::string fault_description;
  bool opened() const { return std::isfinite(time_to_open); }
};

/// What to render during a run; nothing when `out_dir` is empty.
struct DoorRenderRequest {
  std::string out_dir;   ///< key frames <controller>_<event>.png and <controller>.mp4 go here
  bool video = true;     ///< also a video, when ffmpeg is available
};

/// The plan's waypoints mapped to the leader's tool in the world frame. Throws ConfigError
/// naming the waypoint if the follower cannot reach it within its joint limits, or the leader
/// cannot take the same joint positions.
struct MappedPlan {
  std::vector<Eigen::Vector3d> leader_targets;
};
MappedPlan MapPlanToLeader(const DoorStudyConfig& config, sim::World& world);

/// Runs one controller through the plan. Renders key frames (and a video) if asked.
DoorLog RunDoorTrial(const DoorStudyConfig& config, const std::string& controller,
                     const DoorRenderRequest& render = {},
                     const std::function<void(double)>& progress = {});

DoorMetrics ScoreDoor(const DoorStudyConfig& config, const DoorLog& log);

/// A key frame written by a door run.
struct KeyFrame {
  std::string controller;
  std::string event;  ///< approach, handle, contact, open, end; "<event> (<camera>)" for more cameras
  std::string file;   ///< relative to the output folder
};

struct DoorStudyResult {
  std::vector<DoorMetrics> metrics;
  bool render = false;                       ///< whether this run rendered (key frames, videos)
  std::vector<KeyFrame> key_frames;          ///< written by this run
  std::map<std::string, std::string> videos; ///< controller -> MP4 written by this run (relative)
  std::string render_note;                   ///< e.g. "ffmpeg not found: PNG key frames only"
  std::string door;                          ///< the door as simulated (sim::Door::Describe())
  double wall_seconds = 0;
  double simulated_seconds = 0;
};

/// Every controller of the file; logs, figures, key frames and videos under `out`.
DoorStudyResult RunDoorStudy(const DoorStudyConfig& config, const std::string& out, bool render,
                             const std::function<void(double, const std::string&)>& progress = {});

/// A run's body contact: forearm or upper arm in contact for at least this long [s] (a touch, not a graze).
constexpr double kBodyContactMinTime = 0.5;

/// metrics.json of the door study: the study's settings, per controller the metrics, and what
/// this run rendered.
nlohmann::json DoorStudyMetrics(const DoorStudyConfig& config, const DoorStudyResult& result);

/// The task-outcome table (per controller: unlatch and open times, peak forces, work, contact
/// times, faults) from DoorStudyMetrics.
std::string DoorOutcomeMarkdown(const nlohmann::json& metrics);

/// report.md of the door study, rendered from its metrics.json alone (with the paper's door
/// claims). `plots`: whether the figures were drawn.
std::string DoorReport(const nlohmann::json& metrics, const PaperClaims& paper, bool plots);

/// metrics.json, the figures (matplotlib) and report.md (scene, operator, per-phase tables, task
/// outcome, figures, key frames) in `out`. Returns a note about the plots (empty when drawn).
std::string WriteDoorReport(const std::string& out, const DoorStudyConfig& config, const DoorStudyResult& result);

}  // namespace s4c::scenarios
