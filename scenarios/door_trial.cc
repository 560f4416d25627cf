// One door-opening run: the operator's hand plan, the latch, contacts, key frames and video.

#include <s4c/scenarios/door_study.h>

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/video_writer.h>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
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

std::string Vec3(const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof(b), "[%.3f, %.3f, %.3f]", v.x(), v.y(), v.z());
  return b;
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
    const std::string at = config.file + ": operator.waypoints[" + std::to_string(i) + "] (" + w.name + ") at " + Vec3(w.position);
    if (err > 2e-3) {
      char b[64];
      std::snprintf(b, sizeof(b), "%.3f", err);
      throw ConfigError(at + ": outside the follower's workspace (its tool gets no closer than " + std::string(b) +
                        " m within its joint limits), so the leader has no pose that takes it there");
    }
    for (int j = 0; j < q.size(); ++j)
      if (q(j) < llo(j) || q(j) > lhi(j))
        throw ConfigError(at + ": outside the leader's workspace (J" + std::to_string(j + 1) + " would be at " +
                          std::to_string(q(j)) + " rad, beyond the leader's limits)");
    ForwardKinematics(lm, lws, q);
    plan.leader_targets.push_back(X_wl * LinkPose(lm, lws, ltool).translation());
  }
  return plan;
}

DoorLog RunDoorTrial(const DoorStudyConfig& config, const std::string& controller, const DoorRenderRequest& render) {
  sim::SceneConfig scene = LoadScene(ModelPath(config.scene));
  scene.seed = config.settings.seed;
  for (auto& arm : scene.arms) arm.q_initial = config.settings.start;
  sim::World world(scene);
  sim::Door door(world, config.door);
  Bilateral system(world, MakeBilateralConfig(config.settings, controller));
  const MappedPlan mapped = MapPlanToLeader(config, world);
  sim::SimArm& leader = world.arm("leader");
  sim::SimArm& follower = world.arm("follower");
  const RobotModel& lm = leader.model();
  const int hand_link = lm.LinkIndex(config.hand.hand_link);
  const Eigen::Isometry3d X_wl = BodyPose(world.model(), world.data(), "leader/" + lm.spec().base_link);
  const int hand_site = mj_name2id(world.model(), mjOBJ_SITE, ("leader/" + config.hand.hand_link).c_str());
  if (hand_site < 0) throw ConfigError(config.file + ": operator.hand_link: the leader has no link '" + config.hand.hand_link + "'");
  world.SetPointForce(0, "leader", config.hand.hand_link, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  std::vector<BodyPart> parts;
  for (const auto& b : follower.body_names()) parts.push_back(PartOf(b));
  const Eigen::Vector3d hand_start(world.data()->site_xpos + 3 * hand_site);
  const HandPlan plan(hand_start, config.hand.waypoints, mapped.leader_targets);

  // Rendering: key frames at the task's events, and a video if ffmpeg is there.
  std::unique_ptr<sim::OffscreenRenderer> renderer;
  std::unique_ptr<sim::VideoWriter> video;
  DoorLog log;
  log.controller = controller;
  log.door = door.Describe();
  if (!render.out_dir.empty()) {
    fs::create_directories(render.out_dir);
    renderer = std::make_unique<sim::OffscreenRenderer>(world.model(), config.render.width, config.render.height);
    renderer->Render(world.data(), config.render.camera);  // fails early on an unknown camera
    for (const auto& c : config.render.also) renderer->Render(world.data(), c);
    if (render.video && sim::VideoWriter::Available()) {
      log.video = (fs::path(render.out_dir) / (controller + ".mp4")).string();
      video = std::make_unique<sim::VideoWriter>(log.video, config.render.width, config.render.height, config.render.fps);
    }
  }
  auto key_frame = [&](const std::string& event) {
    if (!renderer) return;
    const std::string file = (fs::path(render.out_dir) / (controller + "_" + event + ".png")).string();
    sim::WritePng(file, renderer->Render(world.data(), config.render.camera));
    log.key_frames.emplace_back(event, file);
    for (const auto& camera : config.render.also) {
      const std::string more = (fs::path(render.out_dir) / (controller + "_" + event + "_" + camera + ".png")).string();
      sim::WritePng(more, renderer->Render(world.data(), camera));
      log.key_frames.emplace_back(event + " (" + camera + ")", more);
    }
  };

  const size_t cycles = static_cast<size_t>(std::lround(config.duration / world.control_period()));
  // The log is preallocated, so the loop allocates only when it renders.
  for (auto* v : {&log.q_l, &log.q_f, &log.tau_h_hat, &log.tau_e_hat, &log.tau_h_true, &log.tau_e_true}) v->reserve(cycles);
  for (auto* v : {&log.t, &log.door_angle, &log.handle_angle, &log.hand_power}) v->reserve(cycles);
  for (auto* v : {&log.hand_force, &log.hand_position, &log.hand_target}) v->reserve(cycles);
  log.latched.reserve(cycles);
  log.contact.reserve(cycles);
  log.phase.reserve(cycles);
  DynamicsWorkspace ws(lm);
  Jacobian J;
  double next_frame = 0;
  bool approached = false, unlatched = false, touched = false, opened = false;
  mjtNum vel6[6];
  for (size_t c = 0; c < cycles; ++c) {
    const double t = world.time();
    Eigen::Vector3d xd = Eigen::Vector3d::Zero(), vd = Eigen::Vector3d::Zero();
    int phase = 0;
    plan.At(t, &xd, &vd, &phase);
    const Eigen::Vector3d x(world.data()->site_xpos + 3 * hand_site);
    mj_objectVelocity(world.model(), world.data(), mjOBJ_SITE, hand_site, vel6, 0);
    const Eigen::Vector3d v(vel6[3], vel6[4], vel6[5]);
    const Eigen::Vector3d F = config.hand.stiffness * (xd - x) + config.hand.damping * (vd - v);
    world.UpdatePointForce(0, F);
    door.Update();
    if (system.Cycle() == Status::kFault) {
      if (log.faults == 0) log.fault_description = DescribeFault(system, t);
      ++log.faults;
    }
    log.t.push_back(t);
    log.q_l.push_back(leader.TrueQ());
    log.q_f.push_back(follower.TrueQ());
    log.tau_h_hat.push_back(-system.leader().tau_ext());
    log.tau_e_hat.push_back(system.follower().tau_ext());
    // The hand's torque on the leader's joints: J^T F with F in the leader's base frame.
    ForwardKinematics(lm, ws, leader.TrueQ());
    PointJacobian(lm, ws, hand_link, Eigen::Vector3d::Zero(), &J);
    log.tau_h_true.push_back(J.topRows<3>().transpose() * (X_wl.linear().transpose() * F));
    log.tau_e_true.push_back(-follower.TrueContactTorque());
    log.door_angle.push_back(door.angle());
    log.handle_angle.push_back(door.handle_angle());
    log.latched.push_back(door.latched());
    std::array<double, kBodyParts> contact{};
    for (size_t b = 0; b < parts.size(); ++b) contact[static_cast<int>(parts[b])] += follower.BodyContactForce()[b];
    log.contact.push_back(contact);
    log.hand_force.push_back(F);
    log.hand_position.push_back(x);
    log.hand_target.push_back(xd);
    log.phase.push_back(phase);
    log.hand_power.push_back(F.dot(v));

    if (!approached && t >= plan.ArrivalTime(0)) approached = true, key_frame("approach");
    if (!unlatched && !door.latched()) unlatched = true, key_frame("handle");
    const double body = contact[static_cast<int>(BodyPart::kUpperArm)] + contact[static_cast<int>(BodyPart::kForearm)];
    if (!touched && body > config.contact_threshold) touched = true, key_frame("contact");
    if (!opened && door.angle() >= config.open_angle) opened = true, key_frame("open");
    if (video && t >= next_frame) {
      video->Write(renderer->Render(world.data(), config.render.camera));
      next_frame += 1.0 / config.render.fps;
    }
  }
  key_frame("end");
  if (video) video->Close();
  return log;
}

void DoorLog::WriteCsv(const std::string& path) const {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw Error(path + ": cannot write the door log");
  std::fprintf(f.get(), "t");
  for (const char* g : {"q_l", "q_f", "tau_h_hat", "tau_e_hat", "tau_h_true", "tau_e_true"})
    for (int j = 1; j <= 4; ++j) std::fprintf(f.get(), ",%s%d", g, j);
  std::fprintf(f.get(), ",door_angle,handle_angle,latched,contact_upper_arm,contact_forearm,contact_end_effector,contact_base,"
                        "hand_fx,hand_fy,hand_fz,hand_x,hand_y,hand_z,target_x,target_y,target_z,phase,hand_power\n");
  for (size_t k = 0; k < t.size(); ++k) {
    std::fprintf(f.get(), "%.3f", t[k]);
    for (const auto* v : {&q_l, &q_f, &tau_h_hat, &tau_e_hat, &tau_h_true, &tau_e_true})
      for (int j = 0; j < 4; ++j) std::fprintf(f.get(), ",%.6g", (*v)[k](j));
    std::fprintf(f.get(), ",%.6g,%.6g,%d", door_angle[k], handle_angle[k], latched[k] ? 1 : 0);
    for (double c : contact[k]) std::fprintf(f.get(), ",%.4g", c);
    for (const auto* v : {&hand_force, &hand_position, &hand_target})
      for (int i = 0; i < 3; ++i) std::fprintf(f.get(), ",%.6g", (*v)[k](i));
    std::fprintf(f.get(), ",%d,%.6g\n", phase[k], hand_power[k]);
  }
}

}  // namespace s4c::scenarios
