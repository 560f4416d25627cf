// One door-opening run: the operator's hand plan, the latch, contacts, key frames and video.

#include <s4c/scenarios/door_study.h>

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/video_writer.h>

#include <yaml-cpp/yaml.h>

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

// The hand's desired position over time: minimum-jerk moves between the mapped waypoints.
class HandPlan {
 public:
  HandPlan(const Eigen::Vector3d& start, const std::vector<Waypoint>& waypoints, const std::vector<Eigen::Vector3d>& targets) {
    Eigen::Vector3d from = start;
    double t = 0;
    for (size_t i = 0; i < waypoints.size(); ++i) {
      segments_.push_back({t, waypoints[i].time, waypoints[i].hold, from, targets[i]});
      t += waypoints[i].time + waypoints[i].hold;
      from = targets[i];
    }
  }
  // Desired position and velocity at t; `phase` = the waypoint being approached or held.
  void At(double t, Eigen::Vector3d* x, Eigen::Vector3d* v, int* phase) const noexcept {
    for (size_t i = 0; i < segments_.size(); ++i) {
      const Segment& s = segments_[i];
      if (t < s.start + s.move + s.hold || i + 1 == segments_.size()) {
        const double tau = std::clamp((t - s.start) / s.move, 0.0, 1.0);
        *x = s.from + MinJerk(tau) * (s.to - s.from);
        *v = (tau > 0 && tau < 1 ? MinJerkRate(tau) / s.move : 0.0) * (s.to - s.from);
        *phase = static_cast<int>(i);
        return;
      }
    }
  }
  double ArrivalTime(int i) const { return segments_[i].start + segments_[i].move; }

 private:
  struct Segment {
    double start, move, hold;
    Eigen::Vector3d from, to;
  };
  std::vector<Segment> segments_;
};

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
    plan.leader_targets.push_back(X_wl * LinkPose(lm, lws, ltool).translation());
  }
  return plan;
}

Log MakeDoorLog(std::size_t rows) {
  Log log;
  log.AddScalar("t", "s", "time at the start of the cycle");
  log.AddJoints("q_l", "rad", 4, "leader joint positions (true)");
  log.AddJoints("q_f", "rad", 4, "follower joint positions (true)");
  log.AddJoints("tau_h_hat", "N m", 4, "operator torque as the leader estimates it");
  log.AddJoints("tau_e_hat", "N m", 4, "environment torque as the follower estimates it");
  log.AddJoints("tau_h_true", "N m", 4, "the hand's force on the leader through J^T");
  log.AddJoints("tau_e_true", "N m", 4, "environment torque (minus the contact torques on the follower)");
  log.AddScalar("door_angle", "rad", "door opening angle, 0 = shut");
  log.AddScalar("handle_angle", "rad", "handle travel, 0 = at rest");
  log.AddScalar("latched", "1", "1 while the latch bolt is out");
  log.AddColumns("contact", "N", {"upper_arm", "forearm", "end_effector", "base"},
                 "normal force of all contacts on each part of the follower");
  log.AddColumns("hand_force", "N", {"x", "y", "z"}, "the operator's hand force on the leader's tool (world frame)");
  log.AddColumns("hand_position", "m", {"x", "y", "z"}, "the leader's tool (world frame)");
  log.AddColumns("hand_target", "m", {"x", "y", "z"}, "where the hand pulls it (world frame)");
  log.AddScalar("phase", "1", "index of the waypoint being approached or held");
  log.AddScalar("hand_power", "W", "power of the hand on the leader, F . v");
  log.Reserve(rows);
  return log;
}

namespace {

// The case study around the loop: before each cycle the operator's hand force and the latch;
// after it, one log row, and the renders of the events and the video (which allocate, so they are
// the loop's one exception to the real-time rules; an error is kept and rethrown after the cycle).
class DoorHooks final : public LoopHooks {
 public:
  DoorHooks(const DoorStudyConfig& config, sim::World& world, sim::Door& door, const Bilateral& system,
            const HandPlan& plan, int hand_site, DoorLog& log)
      : config_(config),
        world_(world),
        door_(door),
        system_(system),
        plan_(plan),
        hand_site_(hand_site),
        log_(log),
        leader_(world.arm("leader")),
        follower_(world.arm("follower")),
        lm_(leader_.model()),
        ws_(lm_),
        hand_link_(lm_.LinkIndex(config.hand.hand_link)),
        X_wl_(BodyPose(world.model(), world.data(), "leader/" + lm_.spec().base_link)) {
    for (const auto& b : follower_.body_names()) parts_.push_back(PartOf(b));
    const Log& L = log.log;
    for (const char* name : {"t", "q_l", "q_f", "tau_h_hat", "tau_e_hat", "tau_h_true", "tau_e_true", "door_angle",
                             "handle_angle", "latched", "contact", "hand_force", "hand_position", "hand_target", "phase",
                             "hand_power"})
      ch_.push_back(L.Index(name));
  }

  /// Renders key frames and the video into `dir` (empty: none).
  void EnableRendering(const std::string& dir, bool video) {
    dir_ = dir;
    renderer_ = std::make_unique<sim::OffscreenRenderer>(world_.model(), config_.render.width, config_.render.height);
    renderer_->Render(world_.data(), config_.render.camera);  // fails early on an unknown camera
    for (const auto& c : config_.render.also) renderer_->Render(world_.data(), c);
    if (video && sim::VideoWriter::Available()) {
      log_.video = (fs::path(dir) / (log_.controller + ".mp4")).string();
      video_ = std::make_unique<sim::VideoWriter>(log_.video, config_.render.width, config_.render.height, config_.render.fps);
    }
  }

  void BeforeCycle(const RunLoop&) override {
    t_ = world_.time();
    plan_.At(t_, &xd_, &vd_, &phase_);
    x_ = Eigen::Vector3d(world_.data()->site_xpos + 3 * hand_site_);
    mjtNum vel6[6];
    mj_objectVelocity(world_.model(), world_.data(), mjOBJ_SITE, hand_site_, vel6, 0);
    v_ = Eigen::Vector3d(vel6[3], vel6[4], vel6[5]);
    F_ = config_.hand.stiffness * (xd_ - x_) + config_.hand.damping * (vd_ - v_);
    world_.UpdatePointForce(0, F_);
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
    // The hand's torque on the leader's joints: J^T F with F in the leader's base frame.
    ForwardKinematics(lm_, ws_, q_l);
    PointJacobian(lm_, ws_, hand_link_, Eigen::Vector3d::Zero(), &J_);
    L.Set(ch_[5], J_.topRows<3>().transpose() * (X_wl_.linear().transpose() * F_));
    L.Set(ch_[6], -follower_.TrueContactTorque());
    L.Set(ch_[7], door_.angle());
    L.Set(ch_[8], door_.handle_angle());
    L.Set(ch_[9], door_.latched() ? 1.0 : 0.0);
    Eigen::Vector4d contact = Eigen::Vector4d::Zero();
    for (std::size_t b = 0; b < parts_.size(); ++b) contact(static_cast<int>(parts_[b])) += follower_.BodyContactForce()[b];
    L.Set(ch_[10], contact);
    L.Set(ch_[11], F_);
    L.Set(ch_[12], x_);
    L.Set(ch_[13], xd_);
    L.Set(ch_[14], static_cast<double>(phase_));
    L.Set(ch_[15], F_.dot(v_));
    if (!renderer_ || error_) return;
    try {
      if (!approached_ && t_ >= plan_.ArrivalTime(0)) approached_ = true, KeyFrame("approach");
      if (!unlatched_ && !door_.latched()) unlatched_ = true, KeyFrame("handle");
      const double body = contact(static_cast<int>(BodyPart::kUpperArm)) + contact(static_cast<int>(BodyPart::kForearm));
      if (!touched_ && body > config_.contact_threshold) touched_ = true, KeyFrame("contact");
      if (!opened_ && door_.angle() >= config_.open_angle) opened_ = true, KeyFrame("open");
      if (video_ && t_ >= next_frame_) {
        video_->Write(renderer_->Render(world_.data(), config_.render.camera));
        next_frame_ += 1.0 / config_.render.fps;
      }
    } catch (...) {
      error_ = std::current_exception();
    }
  }

  /// After the run: the last key frame, the video closed; rethrows a rendering error.
  void Finish() {
    Rethrow();
    if (renderer_) KeyFrame("end");
    if (video_) video_->Close();
  }
  void Rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void KeyFrame(const std::string& event) {
    const std::string file = (fs::path(dir_) / (log_.controller + "_" + event + ".png")).string();
    sim::WritePng(file, renderer_->Render(world_.data(), config_.render.camera));
    log_.key_frames.emplace_back(event, file);
    for (const auto& camera : config_.render.also) {
      const std::string more = (fs::path(dir_) / (log_.controller + "_" + event + "_" + camera + ".png")).string();
      sim::WritePng(more, renderer_->Render(world_.data(), camera));
      log_.key_frames.emplace_back(event + " (" + camera + ")", more);
    }
  }

  const DoorStudyConfig& config_;
  sim::World& world_;
  sim::Door& door_;
  const Bilateral& system_;
  const HandPlan& plan_;
  int hand_site_;
  DoorLog& log_;
  sim::SimArm& leader_;
  sim::SimArm& follower_;
  const RobotModel& lm_;
  DynamicsWorkspace ws_;
  int hand_link_;
  Eigen::Isometry3d X_wl_;
  std::vector<BodyPart> parts_;
  std::vector<int> ch_;
  Jacobian J_;
  double t_ = 0;
  Eigen::Vector3d xd_ = Eigen::Vector3d::Zero(), vd_ = Eigen::Vector3d::Zero(), x_, v_, F_;
  int phase_ = 0;
  std::string dir_;
  std::unique_ptr<sim::OffscreenRenderer> renderer_;
  std::unique_ptr<sim::VideoWriter> video_;
  double next_frame_ = 0;
  bool approached_ = false, unlatched_ = false, touched_ = false, opened_ = false;
  std::exception_ptr error_;
};

}  // namespace

DoorLog RunDoorTrial(const DoorStudyConfig& config, const std::string& controller, const DoorRenderRequest& render,
                     const std::function<void(double)>& progress) {
  sim::SceneConfig scene = LoadScene(ModelPath(config.scene));
  scene.seed = config.settings.seed;
  for (auto& arm : scene.arms) arm.q_initial = config.settings.start;
  sim::World world(scene);
  sim::Door door(world, config.door);
  Bilateral system(world, MakeBilateralConfig(config.settings, controller));
  const MappedPlan mapped = MapPlanToLeader(config, world);
  const int hand_site = mj_name2id(world.model(), mjOBJ_SITE, ("leader/" + config.hand.hand_link).c_str());
  if (hand_site < 0) throw ConfigError(config.file + ": operator.hand_link: the leader has no link '" + config.hand.hand_link + "'");
  world.SetPointForce(0, "leader", config.hand.hand_link, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d hand_start(world.data()->site_xpos + 3 * hand_site);
  const HandPlan plan(hand_start, config.hand.waypoints, mapped.leader_targets);

  DoorLog log;
  log.controller = controller;
  log.door = door.Describe();
  const std::size_t cycles = static_cast<std::size_t>(std::lround(config.duration / world.control_period()));
  log.log = MakeDoorLog(cycles);  // preallocated: the loop allocates only when it renders
  DoorHooks hooks(config, world, door, system, plan, hand_site, log);
  if (!render.out_dir.empty()) {
    fs::create_directories(render.out_dir);
    hooks.EnableRendering(render.out_dir, render.video);
  }
  const std::size_t every = static_cast<std::size_t>(std::lround(4.0 / world.control_period()));  // 4 s simulated
  for (std::size_t c = 0; c < cycles; ++c) {
    system.Cycle(&hooks);
    hooks.Rethrow();
    if (progress && (c + 1) % every == 0) progress(static_cast<double>(c + 1) / cycles);
  }
  hooks.Finish();
  const RunLoop& loop = system.loop();
  log.faults = static_cast<int>(loop.faulted_cycles());
  log.fault_description = loop.DescribeFirstFault();
  return log;
}

}  // namespace s4c::scenarios
