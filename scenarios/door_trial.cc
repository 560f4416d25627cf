// One door-opening run: the operator's hand plan, the latch, contacts, key frames and video.

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/hand_plan.h>

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/memory.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/render_worker.h>
#include <s4c/sim/video_writer.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <exception>
#include <memory>

namespace s4c::scenarios {

using namespace yaml;
namespace fs = std::filesystem;

const char* ToString(BodyPart part) {
  switch (part) {
    case BodyPart::kUpperArm: return "upper arm";
    case BodyPart::kForearm: return "forearm";
    case BodyPart::kEndEffector: return "end effector";
    case BodyPart::kOther: return "base";
  }
  return "?";
}

namespace {

// WAM link names to the parts the scoring tells apart: link 3 is the upper arm (shoulder to
// elbow), link 4 the forearm, links 5-7 and the tool the wrist and end effector.
BodyPart PartOf(const std::string& body) {
  if (body.find("link3") != std::string::npos) return BodyPart::kUpperArm;
  if (body.find("link4") != std::string::npos) return BodyPart::kForearm;
  for (const char* p : {"link5", "link6", "link7", "tool"})
    if (body.find(p) != std::string::npos) return BodyPart::kEndEffector;
  return BodyPart::kOther;
}

// Minimum-jerk position fraction and its time derivative factor for tau in [0, 1].
double MinJerk(double tau) { return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau); }
double MinJerkRate(double tau) { return 30 * tau * tau * (1 - 2 * tau + tau * tau); }

Eigen::Isometry3d BodyPose(const mjModel* m, const mjData* d, const std::string& body) {
  const int id = mj_name2id(m, mjOBJ_BODY, body.c_str());
  if (id < 0) throw ConfigError("scene: no body '" + body + "'");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()(r) = d->xpos[3 * id + r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = d->xmat[9 * id + 3 * r + c];
  }
  return X;
}


}  // namespace

HandPlan::HandPlan(const Eigen::Vector3d& start, const Eigen::Matrix3d& start_R, const std::vector<Waypoint>& waypoints,
                   const MappedPlan& targets) {
  Eigen::Vector3d from = start;
  Eigen::Matrix3d from_R = start_R;
  double t = 0;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const Eigen::Matrix3d& to_R = targets.leader_orientations[i];
    const Eigen::AngleAxisd turn(from_R.transpose() * to_R);
    segments_.push_back({t, waypoints[i].time, waypoints[i].hold, from, targets.leader_targets[i], from_R,
                         turn.angle() * turn.axis()});
    t += waypoints[i].time + waypoints[i].hold;
    from = targets.leader_targets[i];
    from_R = to_R;
  }
}

void HandPlan::At(double t, sim::HandTarget* target, int* phase) const noexcept {
  for (size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (t < s.start + s.move + s.hold || i + 1 == segments_.size()) {
      const double tau = std::clamp((t - s.start) / s.move, 0.0, 1.0);
      const double f = MinJerk(tau), rate = tau > 0 && tau < 1 ? MinJerkRate(tau) / s.move : 0.0;
      target->x = s.from + f * (s.to - s.from);
      target->v = rate * (s.to - s.from);
      const double angle = s.turn.norm();
      target->R = angle > 1e-12 ? Eigen::Matrix3d(s.from_R * Eigen::AngleAxisd(f * angle, s.turn / angle)) : s.from_R;
      // R(f) = R_a exp(f [u]): the body rate is u df/dt, in world axes R_a u df/dt.
      target->w = rate * (s.from_R * s.turn);
      *phase = static_cast<int>(i);
      return;
    }
  }
}

HandPlan MakeHandPlan(const DoorStudyConfig& config, const sim::World& world, const MappedPlan& mapped) {
  const int site = mj_name2id(world.model(), mjOBJ_SITE, ("leader/" + config.hand.hand_link).c_str());
  if (site < 0) throw ConfigError(config.file + ": operator.hand_link: the leader has no link '" + config.hand.hand_link + "'");
  const Eigen::Vector3d start(world.data()->site_xpos + 3 * site);
  const Eigen::Matrix3d start_R = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(world.data()->site_xmat + 9 * site);
  return HandPlan(start, start_R, config.hand.waypoints, mapped);
}

MappedPlan MapPlanToLeader(const DoorStudyConfig& config, sim::World& world) {
  const sim::SimArm& follower = world.arm("follower");
  const sim::SimArm& leader = world.arm("leader");
  const RobotModel& fm = follower.model();
  const RobotModel& lm = leader.model();
  const int ftool = fm.LinkIndex(config.hand.tool_link);
  const int ltool = lm.LinkIndex(config.hand.hand_link);
  const Eigen::Isometry3d X_wf = BodyPose(world.model(), world.data(), "follower/" + fm.spec().base_link);
  const Eigen::Isometry3d X_wl = BodyPose(world.model(), world.data(), "leader/" + lm.spec().base_link);
  const JointVector lo = fm.lower_limits(), hi = fm.upper_limits();
  const JointVector llo = lm.lower_limits(), lhi = lm.upper_limits();
  DynamicsWorkspace fws(fm), lws(lm);
  Jacobian J;
  MappedPlan plan;
  JointVector q = config.settings.start;
  constexpr double kMargin = 0.05;  // rad inside the joint limits
  for (size_t i = 0; i < config.hand.waypoints.size(); ++i) {
    const Waypoint& w = config.hand.waypoints[i];
    const Eigen::Vector3d target = X_wf.inverse() * w.position;
    double err = 0;
    // Damped least squares from the previous waypoint's solution, clamped to the limits.
    for (int it = 0; it < 300; ++it) {
      ForwardKinematics(fm, fws, q);
      const Eigen::Vector3d e = target - LinkPose(fm, fws, ftool).translation();
      err = e.norm();
      if (err < 1e-4) break;
      PointJacobian(fm, fws, ftool, Eigen::Vector3d::Zero(), &J);
      const Eigen::MatrixXd Jp = J.topRows<3>();
      const Eigen::VectorXd dq = Jp.transpose() * (Jp * Jp.transpose() + 1e-4 * Eigen::Matrix3d::Identity()).ldlt().solve(e);
      for (int j = 0; j < q.size(); ++j) q(j) = std::clamp(q(j) + dq(j), lo(j) + kMargin, hi(j) - kMargin);
    }
    const std::string at = config.file + ": operator.waypoints[" + std::to_string(i) + "] (" + w.name + ") at [" + Nums(w.position, 3, 'f', ", ") + "]";
    if (err > 2e-3) {
      throw ConfigError(at + ": outside the follower's workspace (its tool gets no closer than " + Num(err, 3, 'f') +
                        " m within its joint limits), so the leader has no pose that takes it there");
    }
    for (int j = 0; j < q.size(); ++j)
      if (q(j) < llo(j) || q(j) > lhi(j))
        throw ConfigError(at + ": outside the leader's workspace (J" + std::to_string(j + 1) + " would be at " +
                          Num(q(j), 3, 'f') + " rad, beyond the leader's limits)");
    ForwardKinematics(lm, lws, q);
    const Eigen::Isometry3d X_lt = LinkPose(lm, lws, ltool);
    plan.leader_targets.push_back(X_wl * X_lt.translation());
    plan.leader_orientations.push_back(X_wl.linear() * X_lt.linear());
  }
  return plan;
}

Log MakeDoorLog(std::size_t rows, const std::string& run, double duration) {
  Log log;
  log.AddScalar("t", "s", "time at the start of the cycle");
  log.AddJoints("q_l", "rad", 4, "leader joint positions (true)");
  log.AddJoints("q_f", "rad", 4, "follower joint positions (true)");
  log.AddJoints("tau_h_hat", "N m", 4, "operator torque as the leader estimates it");
  log.AddJoints("tau_e_hat", "N m", 4, "environment torque as the follower estimates it");
  log.AddJoints("tau_h_true", "N m", 4, "the hand's grasp force and wrist torque on the leader through J^T");
  log.AddJoints("tau_e_true", "N m", 4, "environment torque (minus the contact torques on the follower)");
  log.AddScalar("door_angle", "rad", "door opening angle, 0 = shut");
  log.AddScalar("handle_angle", "rad", "handle travel, 0 = at rest");
  log.AddScalar("latched", "1", "1 while the latch bolt is out");
  log.AddColumns("contact", "N", {"upper_arm", "forearm", "end_effector", "base"},
                 "normal force of all contacts on each part of the follower");
  log.AddColumns("hand_force", "N", {"x", "y", "z"}, "the operator's arm force on the hand (world frame)");
  log.AddColumns("hand_torque", "N m", {"x", "y", "z"}, "the operator's wrist torque on the leader's tool (world frame)");
  log.AddColumns("hand_position", "m", {"x", "y", "z"}, "the leader's tool (world frame)");
  log.AddColumns("hand_target", "m", {"x", "y", "z"}, "where the hand pulls it (world frame)");
  log.AddScalar("phase", "1", "index of the waypoint being approached or held");
  log.AddScalar("hand_power", "W", "power of the operator on the hand, F . v + M . w");
  log.AddJoints("sat_l", "1", 4, "1 where the leader's supervisor clamped the joint's torque at its limit this cycle");
  log.AddJoints("sat_f", "1", 4, "1 where the follower's supervisor clamped the joint's torque at its limit this cycle");
  AddPassivityChannels(&log, 4);  // as a trial logs them
  ReserveSpillingLog(&log, rows, run, duration < 0 ? 0.002 * static_cast<double>(rows) : duration);
  return log;
}

namespace {

// The case study around the loop: before each cycle the operator's hand force and the latch;
// after it, one log row, and the renders of the events and the video (which allocate, so they are
// the loop's one exception to the real-time rules; an error is kept and rethrown after the cycle).
class DoorHooks final : public LoopHooks {
 public:
  DoorHooks(const DoorStudyConfig& config, sim::World& world, sim::Door& door, const Bilateral& system,
            const HandPlan& plan, sim::OperatorHand& hand, DoorLog& log)
      : config_(config),
        world_(world),
        door_(door),
        system_(system),
        plan_(plan),
        hand_(hand),
        log_(log),
        leader_(world.arm("leader")),
        follower_(world.arm("follower")),
        passivity_(log.log) {
    for (const auto& b : follower_.body_names()) parts_.push_back(PartOf(b));
    const Log& L = log.log;
    for (const char* name : {"t", "q_l", "q_f", "tau_h_hat", "tau_e_hat", "tau_h_true", "tau_e_true", "door_angle",
                             "handle_angle", "latched", "contact", "hand_force", "hand_position", "hand_target", "phase",
                             "hand_power", "hand_torque", "sat_l", "sat_f"})
      ch_.push_back(L.Index(name));
  }

  /// Renders key frames and the video into `dir` (empty: none), on a worker thread unless
  /// `threaded` is false.
  void EnableRendering(const std::string& dir, bool video, bool threaded) {
    dir_ = dir;
    sim::RenderWorkerOptions options;
    options.width = config_.render.width;
    options.height = config_.render.height;
    options.threaded = threaded;
    options.passes.reflections = config_.render.reflections;
    options.passes.shadow_size = config_.render.shadow_size;
    options.video_passes = options.passes;
    options.video_passes.shadows = config_.render.video_shadows;
    // Room for a whole run's frames, so that the simulation never waits for the renderer; a run
    // longer than that waits (the jobs are a few hundred bytes each: 4096 take about 2 MB).
    const double frames = video ? config_.duration * config_.render.fps : 0.0;
    options.queue = static_cast<int>(std::clamp(frames + 64.0, 64.0, 4096.0));
    renders_ = std::make_unique<sim::RenderWorker>(world_.model(), options);
    // Unknown cameras fail here, before the run, not at their first event.
    sim::CheckCamera(world_.model(), config_.render.camera);
    for (const auto& [event, cameras] : config_.render.key_frames.Events()) {
      (void)cameras;
      for (const auto& c : config_.render.CamerasOf(event)) sim::CheckCamera(world_.model(), c);
    }
    if (video && sim::VideoWriter::Available()) {
      log_.video = (fs::path(dir) / (log_.controller + ".mp4")).string();
      renders_->OpenVideo(log_.video, config_.render.fps);
      video_ = true;
    }
  }

  void BeforeCycle(const RunLoop&) override {
    t_ = world_.time();
    plan_.At(t_, &target_, &phase_);
    hand_.Apply(target_);
    door_.Update();
  }

  void AfterCycle(const RunLoop&) override {
    Log& L = log_.log;
    if (!L.NewRow()) return;
    const JointVector q_l = leader_.TrueQ();
    L.Set(ch_[0], t_);
    L.Set(ch_[1], q_l);
    L.Set(ch_[2], follower_.TrueQ());
    L.Set(ch_[3], -*system_.leader().external_torque());
    L.Set(ch_[4], *system_.follower().external_torque());
    L.Set(ch_[5], hand_.joint_torque());
    L.Set(ch_[6], -follower_.TrueContactTorque());
    L.Set(ch_[7], door_.angle());
    L.Set(ch_[8], door_.handle_angle());
    L.Set(ch_[9], door_.latched() ? 1.0 : 0.0);
    Eigen::Vector4d contact = Eigen::Vector4d::Zero();
    for (std::size_t b = 0; b < parts_.size(); ++b) contact(static_cast<int>(parts_[b])) += follower_.BodyContactForce()[b];
    L.Set(ch_[10], contact);
    L.Set(ch_[11], hand_.force());
    L.Set(ch_[12], hand_.position());
    L.Set(ch_[13], target_.x);
    L.Set(ch_[14], static_cast<double>(phase_));
    L.Set(ch_[15], hand_.power());
    L.Set(ch_[16], hand_.torque());
    SaturationFlags(system_.leader().saturated_joints(), system_.leader().dof(), &flags_);
    L.Set(ch_[17], flags_);
    SaturationFlags(system_.follower().saturated_joints(), system_.follower().dof(), &flags_);
    L.Set(ch_[18], flags_);
    passivity_.Record(system_, &L);
    if (!renders_ || error_) return;
    try {
      if (!approached_ && t_ >= plan_.ArrivalTime(0)) approached_ = true, KeyFrame("approach");
      if (!unlatched_ && !door_.latched()) unlatched_ = true, KeyFrame("handle");
      const double body = contact(static_cast<int>(BodyPart::kUpperArm)) + contact(static_cast<int>(BodyPart::kForearm));
      if (!touched_ && body > config_.contact_threshold) touched_ = true, KeyFrame("contact");
      if (!opened_ && door_.angle() >= config_.open_angle) opened_ = true, KeyFrame("open");
      if (video_ && t_ >= next_frame_) {
        renders_->SubmitFrame(world_.data(), config_.render.camera, Overlay(""));
        next_frame_ += 1.0 / config_.render.fps;
      }
    } catch (...) {
      error_ = std::current_exception();
    }
  }

  /// After the run: the last key frame, every queued frame written and the video closed;
  /// rethrows a rendering error.
  void Finish() {
    Rethrow();
    if (!renders_) return;
    KeyFrame("end");
    renders_->Finish();
    log_.render_stats = renders_->stats();
  }
  void Rethrow() const {
    if (error_) std::rethrow_exception(error_);
    if (renders_) renders_->Rethrow();
  }

 private:
  // The event's key frames from its cameras: the first named <controller>_<event>.png, the
  // others <controller>_<event>_<camera>.png.
  void KeyFrame(const std::string& event) {
    const std::vector<std::string> cameras = config_.render.CamerasOf(event);
    for (size_t i = 0; i < cameras.size(); ++i) {
      const std::string suffix = i == 0 ? "" : "_" + cameras[i];
      const std::string file = (fs::path(dir_) / (log_.controller + "_" + event + suffix + ".png")).string();
      renders_->SubmitStill(world_.data(), cameras[i], Overlay(event), file);
      log_.key_frames.emplace_back(i == 0 ? event : event + " (" + cameras[i] + ")", file);
    }
  }

  // What a frame says about itself: simulated time, the hand plan's phase (the waypoint being
  // approached or held), the controller and, on a key frame, its event.
  sim::TextOverlay Overlay(const std::string& event) const {
    sim::TextOverlay text;
    if (!config_.render.overlay) return text;
    const auto& waypoints = config_.hand.waypoints;
    char time[32];
    std::snprintf(time, sizeof time, "%.2f s", world_.time());
    text.labels = "time\nphase\ncontroller";
    text.values = std::string(time) + "\n" +
                  (phase_ >= 0 && phase_ < static_cast<int>(waypoints.size())
                       ? waypoints[static_cast<size_t>(phase_)].name + " (" + std::to_string(phase_ + 1) + "/" +
                             std::to_string(waypoints.size()) + ")"
                       : std::string("-")) +
                  "\n" + log_.controller;
    if (!event.empty()) {
      text.labels += "\nkey frame";
      text.values += "\n" + event;
    }
    return text;
  }

  const DoorStudyConfig& config_;
  sim::World& world_;
  sim::Door& door_;
  const Bilateral& system_;
  const HandPlan& plan_;
  sim::OperatorHand& hand_;
  DoorLog& log_;
  sim::SimArm& leader_;
  sim::SimArm& follower_;
  std::vector<BodyPart> parts_;
  std::vector<int> ch_;
  PassivityRecorder passivity_;
  JointVector flags_;
  double t_ = 0;
  sim::HandTarget target_;
  int phase_ = 0;
  std::string dir_;
  std::unique_ptr<sim::RenderWorker> renders_;
  bool video_ = false;
  double next_frame_ = 0;
  bool approached_ = false, unlatched_ = false, touched_ = false, opened_ = false;
  std::exception_ptr error_;
};

}  // namespace

sim::SceneConfig DoorScene(const DoorStudyConfig& config, std::uint64_t seed) {
  sim::SceneConfig scene = LoadScene(ModelPath(config.scene));
  scene.seed = seed;
  for (auto& arm : scene.arms) {
    arm.q_initial = config.settings.start;
    if (arm.name == "leader") sim::AddHandPayload(&arm, config.hand.hand_link, config.hand);
  }
  return scene;
}

DoorLog RunDoorTrial(const DoorStudyConfig& config, const std::string& controller, const DoorRenderRequest& render,
                     const std::function<void(double)>& progress, bool stop_when_unstable,
                     CycleObserver* observer) {
  sim::World world(DoorScene(config, config.settings.seed));
  sim::Door door(world, config.door);
  Bilateral system(world, MakeBilateralConfig(config.settings, controller));
  const HandPlan plan = MakeHandPlan(config, world, MapPlanToLeader(config, world));
  sim::OperatorHand hand(world, "leader", config.hand.hand_link, config.hand);

  DoorLog log;
  log.controller = controller;
  log.door = door.Describe();
  const std::size_t cycles = static_cast<std::size_t>(std::lround(config.duration / world.control_period()));
  log.log = MakeDoorLog(cycles, "door: " + controller, config.duration);  // preallocated: the loop allocates only when it renders
  // The log keeps one chunk in memory; the loop below spills it between cycles.
  DoorHooks hooks(config, world, door, system, plan, hand, log);
  if (!render.out_dir.empty()) {
    fs::create_directories(render.out_dir);
    hooks.EnableRendering(render.out_dir, render.video, render.threaded);
  }
  const std::size_t every = static_cast<std::size_t>(std::lround(4.0 / world.control_period()));  // 4 s simulated
  const sim::SimArm& leader = world.arm("leader");
  const sim::SimArm& follower = world.arm("follower");
  CycleInfo info;  // for the observer: the plan's target at the cycle's start, as the hooks applied it
  info.cycles = cycles;
  sim::HandTarget target;
  int phase = 0;
  for (std::size_t c = 0; c < cycles; ++c) {
    if (observer) info.t = world.time();
    system.Cycle(&hooks);
    hooks.Rethrow();
    log.log.Spill();
    if (progress && (c + 1) % every == 0) progress(static_cast<double>(c + 1) / cycles);
    if (observer) {
      plan.At(info.t, &target, &phase);
      info.cycle = c;
      info.phase = config.hand.waypoints[static_cast<std::size_t>(phase)].name.c_str();
      info.hand_target = &target;
      if (!observer->AfterCycle(world, info)) break;
    }
    // What follows a fault or a separation is not the controller's behaviour any more.
    if (stop_when_unstable && (system.loop().faulted_cycles() > 0 ||
                               (leader.TrueQ() - follower.TrueQ()).cwiseAbs().maxCoeff() >= kDoorSeparationLimit))
      break;
  }
  hooks.Finish();
  const RunLoop& loop = system.loop();
  log.faults = static_cast<int>(loop.faulted_cycles());
  log.fault_description = loop.DescribeFirstFault();
  log.first_fault = loop.first_fault();
  return log;
}

}  // namespace s4c::scenarios
