#pragma once
// The door-opening case study (the paper's Section IV-F). An operator model holds the leader's
// handle and pulls it along a task plan (approach, press the handle, push the door open, walk
// the arm through); the follower turns the door handle and pushes the panel with its end
// effector and then its forearm and upper arm. The operator feels the leader's force feedback,
// so a controller's transparency changes what happens.
//
// Operator (sim/door_hand.h): a hand of mass m on the leader's tool point, pulled by the arm's
// endpoint spring-damper F = K (x_d - x) + D (v_d - v), and a wrist spring-damper on the tool's
// orientation; the pose (x_d, R_d) moves from waypoint to waypoint with minimum-jerk profiles.
// The waypoints are positions of the follower's tool in the world frame of the scene (where the
// door is); they are mapped to the leader's workspace through the follower's inverse kinematics
// and the leader's forward kinematics (which also gives the orientation the wrist holds at each
// waypoint), since the controllers couple the arms joint by joint.
//
// Scoring uses the sim's truth: contacts per link (upper arm, forearm, end effector), the exact
// contact torques on the follower, the hand's force on the leader.

#include <s4c/controller/run/log.h>
#include <s4c/scenarios/claims.h>
#include <s4c/scenarios/cycle_observer.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/jobs.h>
#include <s4c/sim/door.h>
#include <s4c/sim/door_hand.h>
#include <s4c/sim/render_worker.h>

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

/// The operator: the hand's impedance and mass (sim::HandConfig, the same keys flat in the
/// `operator:` block), the links it holds and places, and the plan.
struct OperatorConfig : sim::HandConfig {
  std::string hand_link = "wam_tool";  ///< leader link the hand holds
  std::string tool_link = "wam_tool";  ///< follower link the waypoints place
  std::vector<Waypoint> waypoints;
  template <class Archive>
  void Serialize(Archive* a) {
    sim::HandConfig::Serialize(a);  // stiffness, damping, mass, weight_supported, rotational_*
    a->Visit("hand_link", &hand_link);
    a->Visit("tool_link", &tool_link);
    a->Visit("waypoints", &waypoints, kRequired);
  }
};

/// The scene cameras of each key frame's event (render.key_frames); an event left empty is
/// rendered from render.camera and render.also. The first camera's file is
/// <controller>_<event>.png, the others' <controller>_<event>_<camera>.png.
struct KeyFrameCameras {
  std::vector<std::string> approach;  ///< the tool reaches the first waypoint
  std::vector<std::string> handle;    ///< the latch releases
  std::vector<std::string> contact;   ///< the upper arm or forearm first touches something
  std::vector<std::string> open;      ///< the door passes open_angle
  std::vector<std::string> end;       ///< the run's last state
  /// The events in the order a run meets them, with their camera lists.
  std::vector<std::pair<const char*, const std::vector<std::string>*>> Events() const {
    return {{"approach", &approach}, {"handle", &handle}, {"contact", &contact}, {"open", &open}, {"end", &end}};
  }
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("approach", &approach);
    a->Visit("handle", &handle);
    a->Visit("contact", &contact);
    a->Visit("open", &open);
    a->Visit("end", &end);
  }
};

struct DoorRenderConfig {
  std::string camera = "door";        ///< the video, and key frames of events without their own cameras
  std::vector<std::string> also;      ///< more cameras for those key frames
  KeyFrameCameras key_frames;         ///< cameras per event (empty: camera, then also)
  int width = 640, height = 480;
  double fps = 25.0;
  bool overlay = true;                ///< time, phase and controller written on each frame
  /// The floor's mirror image: at the scene's 5 % reflectance barely visible, and a second
  /// scene pass that costs about a quarter of a frame (docs/benchmarks.md, Rendering).
  bool reflections = false;
  int shadow_size = 1024;             ///< shadow map [px]; 0: the scene's (2048, no visible difference)
  /// Shadows in the video's frames: they take about 40 % of a frame; without them the arm looks
  /// less grounded but its motion reads the same. Key frames always have them.
  bool video_shadows = false;
  /// The cameras of `event`'s key frames: its key_frames list, else camera and also.
  std::vector<std::string> CamerasOf(const std::string& event) const;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("camera", &camera);
    a->Visit("also", &also);
    a->Visit("key_frames", &key_frames);  // event: [cameras]
    a->Visit("width", &width);    // [px], even
    a->Visit("height", &height);  // [px], even
    a->Visit("fps", &fps);        // of the video
    a->Visit("overlay", &overlay);
    a->Visit("reflections", &reflections);
    a->Visit("shadow_size", &shadow_size);  // [px], 0: the scene's
    a->Visit("video_shadows", &video_shadows);
  }
};

/// The operator sweep (`s4c door-sweep`): a grid of the hand's K, D and m, and per grid point
/// and controller the stability margin (DoorSweepCell).
struct DoorSweepConfig {
  std::vector<double> stiffness{300.0, 650.0, 1000.0};  ///< K [N/m]
  std::vector<double> damping{5.0, 27.5, 50.0};         ///< D [N s/m]
  std::vector<double> mass{0.0, 1.0, 2.0};              ///< m [kg]
  /// Force-feedback gains searched for the margin (the controller's own gain is added), 0..1.
  std::vector<double> gains{0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  std::vector<std::string> controllers{"2c-GC", "4c-GC", "4c-DC"};  ///< empty: the study's
  double duration = 0.0;  ///< per run [s]; 0: the study's
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("stiffness", &stiffness);      // [N/m]
    a->Visit("damping", &damping);          // [N s/m]
    a->Visit("mass", &mass);                // [kg]
    a->Visit("gains", &gains);              // Cf (4c) or K (FF, LFB), 0..1
    a->Visit("controllers", &controllers);  // empty: the study's
    a->Visit("duration", &duration);        // [s], 0: the study's
  }
  /// The --quick grid: 2 x 2 x 2 (the ends of each range), gains 0, 0.5, 1, 2c-GC and 4c-DC,
  /// 3 s per run: a smoke test of the whole pipeline, not a measurement.
  static DoorSweepConfig Quick();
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
  DoorSweepConfig sweep;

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
    a->Visit("sweep", &sweep);  // s4c door-sweep's grid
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
  FirstFault first_fault;  ///< the same first fault, as the run loop recorded it
  std::vector<std::pair<std::string, std::string>> key_frames;  ///< (event, PNG file) written
  std::string video;                                             ///< MP4 written, if any
  sim::RenderWorkerStats render_stats;                           ///< where the rendering's time went
  std::string door;                                              ///< sim::Door::Describe()
  /// Simulated time of the last row [s] (0 for an empty log).
  double end_time() const { return log.rows() ? log.Value(log.Index("t"), log.rows() - 1) : 0.0; }
  void WriteCsv(const std::string& path) const { s4c::WriteCsv(log, path); }
};

/// The channels of a door log: t, q_l, q_f, tau_h_hat, tau_e_hat, tau_h_true, tau_e_true (as in
/// a trial log), door_angle, handle_angle, latched (1 while the bolt is out), contact (normal
/// force on the follower per body part: upper_arm, forearm, end_effector, base), hand_force,
/// hand_position, hand_target (world frame), phase (waypoint index), hand_power (F . v), sat_l,
/// sat_f, and the passivity observer's ein, eout, w, pcd per side (_l, _f) as a trial log's.
/// Room for `rows` rows, spilling (Log::ReserveSpilling): its owner calls Spill between cycles.
/// `run` names the run and `duration` is its length [s] (< 0: rows x 2 ms) for the up-front
/// refusal of a log that would not fit (ReserveSpillingLog in scenarios/memory.h).
Log MakeDoorLog(std::size_t rows, const std::string& run = "door run", double duration = -1);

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
  /// Torque saturation per joint over the whole run: [0] the leader, [1] the follower.
  SaturationTime saturation[2];
  /// The channel's passivity observer, as TrialMetrics has it: the lowest energy the channel
  /// held over the run, summed over the joints [J]; per side the lowest observed W, the energy
  /// the passivity controller dissipated [J] and the share of cycles it damped. NaN for a
  /// controller without an observer.
  double channel_min_energy = NAN;
  double observed_min[2] = {NAN, NAN}, dissipated[2] = {NAN, NAN}, damping_fraction[2] = {NAN, NAN};
  bool opened() const { return std::isfinite(time_to_open); }
};

/// What to render during a run; nothing when `out_dir` is empty.
struct DoorRenderRequest {
  std::string out_dir;   ///< key frames <controller>_<event>.png and <controller>.mp4 go here
  bool video = true;     ///< also a video, when ffmpeg is available
  bool threaded = true;  ///< render on a worker thread (false: on the simulation's, as a reference)
};

/// The plan's waypoints mapped to the leader's tool in the world frame. Throws ConfigError
/// naming the waypoint if the follower cannot reach it within its joint limits, or the leader
/// cannot take the same joint positions.
struct MappedPlan {
  std::vector<Eigen::Vector3d> leader_targets;
  std::vector<Eigen::Matrix3d> leader_orientations;  ///< the leader's tool at each waypoint (world)
};
MappedPlan MapPlanToLeader(const DoorStudyConfig& config, sim::World& world);

/// The door study's scene with both arms at the study's start pose and the operator's hand
/// carried by the leader, its plant seeded with `seed`.
sim::SceneConfig DoorScene(const DoorStudyConfig& config, std::uint64_t seed);

/// The arms count as separated (the run as unstable) once some joint of the leader and the
/// follower is this far apart [rad] (TrialMetrics::stable's bound).
constexpr double kDoorSeparationLimit = 0.5;

/// Runs one controller through the plan. Renders key frames (and a video) if asked. With
/// `stop_when_unstable`, the run ends at the first fault or separation (the log ends there).
/// With `observer`, calls it after every cycle (with the phase and the hand's target) and ends
/// the run early when it returns false.
DoorLog RunDoorTrial(const DoorStudyConfig& config, const std::string& controller,
                     const DoorRenderRequest& render = {},
                     const std::function<void(double)>& progress = {}, bool stop_when_unstable = false,
                     CycleObserver* observer = nullptr);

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
  std::map<std::string, sim::RenderWorkerStats> render_stats;  ///< controller -> where its renders' time went
  std::string door;                          ///< the door as simulated (sim::Door::Describe())
  double wall_seconds = 0;
  double simulated_seconds = 0;
};

/// Every controller of the file (one job each: `parallel`'s workers run them side by side);
/// logs, figures, key frames and videos under `out`. Results in the file's controller order.
DoorStudyResult RunDoorStudy(const DoorStudyConfig& config, const std::string& out, bool render,
                             const std::function<void(double, const std::string&)>& progress = {},
                             const Parallel& parallel = {});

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

// --- the operator sweep (door_sweep.cc) ---------------------------------------------------

/// Stable door run: no supervisor fault and the arms never more than kDoorSeparationLimit apart
/// at any joint (the transparency sweep's definition). `max_separation` [rad] if given.
bool DoorRunStable(const DoorLog& log, double* max_separation = nullptr);

/// One door run of the sweep.
struct DoorSweepRun {
  double gain = 0;           ///< force-feedback gain of the run (NaN: the controller has none)
  bool stable = false;
  int faults = 0;
  double max_separation = 0; ///< [rad]
  double end_time = 0;       ///< where the run ended (a run stops at its first fault) [s]
  std::string fault;         ///< the first fault, e.g. "follower: velocity limit at joint 4, t = 1.184 s (cycle 592)"
};

/// One grid point for one controller.
///
/// Stability margin, for a controller with a force channel (4c-GC, 4c-DC: Cf on both sides;
/// 2c-GC-FF, 2c-GC-LFB: their K): the largest gain of the searched grid at which the door run
/// is stable (DoorRunStable), found by bisection over the grid on the assumption that a stable
/// gain has only stable gains below it. The file's gain is part of the grid, so
/// `nominal_stable` is exact under that assumption. A two-channel controller has no gain to
/// search: one run at the file's settings says whether it is stable.
struct DoorSweepCell {
  double stiffness = 0, damping = 0, mass = 0;
  std::string controller;
  std::string gain_name;      ///< "Cf", "K", or empty (no force channel)
  double nominal_gain = NAN;  ///< the file's gain
  double margin = NAN;        ///< largest stable gain; NaN: unstable at every gain, or none to search
  bool margin_is_top = false; ///< the grid's largest gain was stable (the margin is at least that)
  bool nominal_stable = false;
  std::vector<DoorSweepRun> runs;
};

struct DoorSweepResult {
  DoorSweepConfig sweep;
  std::vector<DoorSweepCell> cells;  ///< mass, then damping, then stiffness, then controller
  double wall_seconds = 0;
  int runs = 0;
};

/// The cells of the sweep, one job each, in the order of DoorSweepResult::cells:
/// "<controller>, K = <K> N/m, D = <D> N s/m, m = <m> kg".
std::vector<std::string> DoorSweepJobNames(const DoorStudyConfig& config);

/// The grid of `config.sweep` over the controllers (the cells of `parallel.shard`, on
/// `parallel.workers` threads; a cell's bisection runs in its own job). `progress(done, total,
/// label)` per cell. Throws FieldError on an empty axis or a value out of range (the hand's own
/// checks, gains in 0..1, an unknown controller).
DoorSweepResult RunDoorSweep(const DoorStudyConfig& config,
                             const std::function<void(int, int, const std::string&)>& progress = {},
                             const Parallel& parallel = {});

/// metrics.json of the sweep (settings, the margin's definition, every cell with its runs).
nlohmann::json DoorSweepMetrics(const DoorStudyConfig& config, const DoorSweepResult& result);
/// report.md of the sweep, from its metrics alone: per controller a margin table per hand mass.
std::string DoorSweepReport(const nlohmann::json& metrics, bool plot);
/// metrics.json, door_sweep_<controller>.csv, the heat maps (door_sweep.png, matplotlib) and
/// report.md in `out`. Returns a note about the plot (empty when drawn).
std::string WriteDoorSweepReport(const std::string& out, const DoorStudyConfig& config, const DoorSweepResult& result);

}  // namespace s4c::scenarios
