#include <s4c/hw/arm_program.h>

#include <s4c/controller/ident/regressor.h>
#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/io/parameter_file.h>
#include <s4c/controller/teleop/registry.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace s4c::hw {

namespace {

constexpr int kMaxTransitions = 256;
// [s] after a transition in which its torque steps count: the jump a transition itself causes
// (its ramps spread the rest by design), not the motion that follows it.
constexpr double kTransitionWindow = 0.020;

std::string Fmt(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), format, v);
  return b;
}

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
    } else {
      o += c;
    }
  }
  return o + "\"";
}

// The bound address: the configured host with the port the socket got.
std::string Bound(const std::string& local, int port) { return local.substr(0, local.rfind(':')) + ":" + std::to_string(port); }

}  // namespace

// Around the loop: the backend's hooks, then one log row, the transitions and the progress
// atomics. Real-time safe: fixed arrays, relaxed atomics, the lock-free queue.
class ArmProgram::Hooks final : public LoopHooks {
 public:
  Hooks(ArmProgram& p, int dof)
      : min_observed_(JointVector::Constant(dof, std::numeric_limits<double>::infinity())),
        p_(p),
        dof_(dof),
        last_tau_(JointVector::Zero(dof)) {}

  void BeforeCycle(const RunLoop& loop) override {
    if (p_.request_.exchange(false, std::memory_order_relaxed)) p_.side_->RequestLink();
    if (LoopHooks* h = p_.backend_->hooks()) h->BeforeCycle(loop);
  }
  void AfterUpdate(const RunLoop& loop) override {
    if (LoopHooks* h = p_.backend_->hooks()) h->AfterUpdate(loop);
  }
  void AfterCycle(const RunLoop& loop) override {
    if (LoopHooks* h = p_.backend_->hooks()) h->AfterCycle(loop);
    const ArmSide& side = *p_.side_;
    const ArmState& s = loop.state(0);
    const JointVector& tau = loop.torque(0);
    double step = 0.0;
    if (loop.cycle() > 1)
      for (int j = 0; j < dof_; ++j) step = std::max(step, std::fabs(tau(j) - last_tau_(j)));
    last_tau_ = tau;
    const LinkState state = side.link_life().state();
    if (loop.cycle() == 1) last_state_ = state;
    if (state != last_state_) {
      if (transitions_ < kMaxTransitions) {
        LinkTransition& x = record_[transitions_];
        x.t = s.t;
        x.from = last_state_;
        x.to = state;
        x.max_torque_step = step;
        ++transitions_;
      } else {
        ++transitions_dropped_;
      }
      last_state_ = state;
      since_transition_ = s.t;
    } else if (transitions_ > 0 && transitions_ <= kMaxTransitions && s.t - since_transition_ <= kTransitionWindow) {
      double& m = record_[transitions_ - 1].max_torque_step;
      m = std::max(m, step);
    }
    if (state == LinkState::kLinked) {
      time_linked_ += loop.clock().period();
      ever_linked_ = true;
    }
    const double rtt = side.round_trip();
    if (rtt >= 0 && loop.received(0)) rtt_.Add(static_cast<std::int64_t>(rtt * 1e9));

    // One log row (columns in ArmProgram's constructor).
    LogRecord& r = row_;
    int k = 0;
    auto put = [&](double v) { r.values[k++] = v; };
    auto put_joints = [&](const JointVector& v) {
      for (int j = 0; j < dof_; ++j) put(j < v.size() ? v(j) : std::numeric_limits<double>::quiet_NaN());
    };
    const Message& in = loop.last_received(0);
    put(s.t);
    put_joints(s.q);
    put_joints(s.dq);
    put_joints(tau);
    put(static_cast<double>(loop.status(0)));
    put(static_cast<double>(state));
    put(side.link_life().coupling());
    put(rtt);
    put(loop.received(0) ? 1.0 : 0.0);
    put(in.q.size() ? in.t : std::numeric_limits<double>::quiet_NaN());
    put_joints(in.q);
    put(in.q.size() ? static_cast<double>(in.status) : std::numeric_limits<double>::quiet_NaN());
    put_joints(side.tau_ext());
    put_joints(in.tau_ext);
    put(p_.clock_->last_lateness());
    put(static_cast<double>(side.saturated_joints()));
    if (const PassivityObserver* pc = side.passivity()) {
      put_joints(pc->energy_in());
      put_joints(pc->energy_out());
      put_joints(pc->observed());
      put_joints(pc->dissipated());
      for (int j = 0; j < dof_ && j < pc->observed().size(); ++j) min_observed_(j) = std::min(min_observed_(j), pc->observed()(j));
    } else {
      for (int c = 0; c < 4 * dof_; ++c) put(std::numeric_limits<double>::quiet_NaN());
    }
    p_.backend_->RecordExtra(loop, &r.values[k]);
    r.count = static_cast<int>(p_.columns_.size());
    if (p_.log_) p_.log_->Push(r);

    cycles.store(loop.cycle(), std::memory_order_relaxed);
    link_state.store(static_cast<int>(state), std::memory_order_relaxed);
    coupling.store(side.link_life().coupling(), std::memory_order_relaxed);
    round_trip.store(rtt, std::memory_order_relaxed);
    max_lateness.store(std::max(max_lateness.load(std::memory_order_relaxed), p_.clock_->last_lateness()),
                       std::memory_order_relaxed);
    overruns.store(p_.clock_->overruns(), std::memory_order_relaxed);
    faulted.store(loop.faulted_cycles() > 0, std::memory_order_relaxed);
  }

  std::atomic<std::uint64_t> cycles{0}, overruns{0};
  std::atomic<int> link_state{0};
  std::atomic<double> coupling{0}, round_trip{-1}, max_lateness{0};
  std::atomic<bool> faulted{false};

  // Read after the real-time thread ended.
  std::array<LinkTransition, kMaxTransitions> record_{};
  int transitions_ = 0;
  std::uint64_t transitions_dropped_ = 0;
  double time_linked_ = 0.0;
  bool ever_linked_ = false;
  DurationHistogram rtt_;
  JointVector min_observed_;  // the smallest W per joint so far [J]

 private:
  ArmProgram& p_;
  int dof_;
  JointVector last_tau_;
  LinkState last_state_ = LinkState::kSync;
  double since_transition_ = 0.0;
  LogRecord row_{};
};

// The loop as a backend that drives the cycle calls it: the same cycle the real-time thread runs
// (RunRealTime), with the program's clock observing instead of pacing.
class ArmProgram::Driven final : public DrivenLoop {
 public:
  explicit Driven(ArmProgram& p)
      : p_(p),
        cycles_(p.deployment_.duration > 0 ? static_cast<std::uint64_t>(std::llround(p.deployment_.duration / p.clock_->period()))
                                           : std::numeric_limits<std::uint64_t>::max()) {}

  void RunCycle() noexcept override {
    if (p_.done_.load(std::memory_order_acquire) || p_.stop_.load(std::memory_order_relaxed) || ran_ >= cycles_) {
      // Between the run's end and the backend's StopCycles the arm still gets cycles: it must
      // hold, not replay the last torque.
      p_.backend_->arm().Hold();
      p_.done_.store(true, std::memory_order_release);
      return;
    }
    p_.clock_->Observe();
    p_.loop_->Cycle(p_.hooks_.get());
    p_.clock_->EndWork();
    ++ran_;
  }
  void End(const char* event) noexcept override {
    const char* none = nullptr;
    p_.arm_event_.compare_exchange_strong(none, event);
    p_.stop_.store(true, std::memory_order_relaxed);
    // Finish may go ahead even if the arm sends no further cycle (an E-stop): StopCycles, not
    // this flag, is what guarantees no cycle runs while it reads the loop.
    p_.done_.store(true, std::memory_order_release);
  }
  void RequestLink() noexcept override { p_.RequestLink(); }

 private:
  ArmProgram& p_;
  const std::uint64_t cycles_;
  std::uint64_t ran_ = 0;
};

ArmProgram::ArmProgram(const Deployment& d, const ArmBackendFactory& backend) : deployment_(d) {
  const ArmFile arm = LoadArmFile(d.arm);
  model_ = std::make_unique<RobotModel>(RobotModel::FromUrdfFile(arm.urdf_path, arm.chain));
  const ParameterFile file = LoadParameterFile(d.parameters, *model_);
  Regressor regressor(*model_, file.options);
  params_ = file.Parameters(regressor, Estimate::kFeasible);
  if (d.viscous_only) params_.coulomb.setZero();

  ArmSideConfig side = d.controller.side;
  side.role = d.leader() ? Role::kLeader : Role::kFollower;
  side.supervisor = d.safety;
  side.supervisor.FillFrom(SupervisorConfig::FromModel(*model_));
  controller_ = MakeController(d.controller.architecture, {side.role, *model_, params_, side, d.realtime.period});
  side_ = dynamic_cast<ArmSide*>(controller_.get());
  if (!side_)
    throw ConfigError(d.file + ": controller.architecture: '" + d.controller.architecture +
                      "' is not an ArmSide; the per-arm program needs a side's link life");

  UdpLinkConfig lc;
  lc.role = d.leader() ? PacketRole::kLeader : PacketRole::kFollower;
  lc.joints = model_->dof();
  lc.local = d.link.local;
  lc.peer = d.link.peer;
  lc.restart_silence = d.link.restart_silence;
  link_ = std::make_unique<UdpLink>(lc);
  clock_ = std::make_unique<RealTimeClock>(d.realtime);
  setup_ = std::make_unique<RealTimeSetup>(d.realtime);

  backend_ = backend(ArmProgramContext{deployment_, *model_, *side_, *clock_});
  if (!backend_) throw ConfigError(d.file + ": backend '" + d.backend + "' could not be built");
  if (std::abs(backend_->arm().period() - d.realtime.period) > 1e-12)
    throw ConfigError(d.file + ": realtime.period: " + FormatNumber(d.realtime.period) + " s, but the backend's arm runs at " +
                      FormatNumber(backend_->arm().period()) + " s");

  const int n = model_->dof();
  auto joints = [&](const std::string& name, const std::string& unit) {
    for (int j = 0; j < n; ++j) columns_.push_back(name + ".J" + std::to_string(j + 1) + "[" + unit + "]");
  };
  columns_.push_back("t[s]");
  joints("q", "rad");
  joints("dq", "rad/s");
  joints("tau", "N m");
  columns_.insert(columns_.end(), {"status[1]", "link_state[1]", "coupling[1]", "rtt[s]", "received[1]", "peer_t[s]"});
  joints("peer_q", "rad");
  columns_.push_back("peer_status[1]");
  joints("tau_ext", "N m");
  joints("peer_tau_ext", "N m");
  columns_.push_back("lateness[s]");
  // Bit j set: the supervisor clamped joint j+1's torque at its limit this cycle (exact in a
  // double up to 2^53, far past kMaxDof bits).
  columns_.push_back("saturated[1]");
  // The passivity observer at this side's port (controller/teleop/passivity.h): the energy the
  // arm put into the channel, the energy the channel gave out, W = the peer's input received
  // less this side's output, and what the passivity controller dissipated. Cumulative.
  joints("E_in", "J");
  joints("E_out", "J");
  joints("W", "J");
  joints("dissipated", "J");
  for (const std::string& c : backend_->ExtraColumns()) columns_.push_back(c);
  if (static_cast<int>(columns_.size()) > LogRecord::kMaxValues)
    throw ConfigError(d.file + ": the side's log has " + std::to_string(columns_.size()) + " columns, more than a log record's " +
                      std::to_string(LogRecord::kMaxValues));

  LoopArm a;
  a.name = d.role;
  a.backend = &backend_->arm();
  a.controller = controller_.get();
  a.side = d.side();
  loop_ = std::make_unique<RunLoop>(std::vector<LoopArm>{a}, backend_->clock(), link_.get());
  hooks_ = std::make_unique<Hooks>(*this, n);
  if (backend_->drives_cycle()) driven_ = std::make_unique<Driven>(*this);
}

ArmProgram::~ArmProgram() {
  Stop();
  if (thread_.joinable()) thread_.join();
  if (driven_ && started_ && !cycles_stopped_) {
    try {
      backend_->StopCycles();
    } catch (...) {
    }
  }
}

void ArmProgram::SetPeer(const std::string& peer) {
  if (started_) throw ConfigError("arm program: SetPeer after Start");
  link_->SetPeer(peer);
  deployment_.link.peer = peer;
}

std::string ArmProgram::StartLine() const {
  return deployment_.role + ": " + deployment_.controller.architecture + " bound " + Bound(deployment_.link.local, local_port()) +
         ", peer " + deployment_.link.peer + ", relink " +
         (deployment_.controller.side.link_policy.relink == Relink::kAuto ? "auto" : "request") + "; " + backend_->Describe();
}

void ArmProgram::Start() {
  if (started_.exchange(true)) throw ConfigError("arm program: started twice");
  // The writer's thread first: it must not inherit the real-time thread's priority.
  if (!deployment_.log.empty()) {
    std::filesystem::create_directories(deployment_.log);
    log_ = std::make_unique<LogWriter>((std::filesystem::path(deployment_.log) / kSideLogFile).string(), columns_);
  }
  if (driven_) {
    // The backend's thread is real-time already (libbarrett's execution manager): the
    // deployment's realtime block paces and places nothing here.
    loop_->Reset();
    clock_->Start();
    backend_->StartCycles(driven_.get());
    return;
  }
  thread_ = std::thread([this] { RunRealTime(); });
}

void ArmProgram::RunRealTime() noexcept {
  realtime_report_ = setup_->Apply(stderr);
  loop_->Reset();
  clock_->Start();
  const std::uint64_t cycles = deployment_.duration > 0
                                   ? static_cast<std::uint64_t>(std::llround(deployment_.duration / clock_->period()))
                                   : std::numeric_limits<std::uint64_t>::max();
  for (std::uint64_t k = 0; k < cycles && !stop_.load(std::memory_order_relaxed); ++k) loop_->Cycle(hooks_.get());
  done_.store(true, std::memory_order_release);
}

ArmProgress ArmProgram::Progress() const noexcept {
  ArmProgress p;
  p.cycles = hooks_->cycles.load(std::memory_order_relaxed);
  p.state = static_cast<LinkState>(hooks_->link_state.load(std::memory_order_relaxed));
  p.coupling = hooks_->coupling.load(std::memory_order_relaxed);
  p.rtt = hooks_->round_trip.load(std::memory_order_relaxed);
  p.max_lateness = hooks_->max_lateness.load(std::memory_order_relaxed);
  p.overruns = hooks_->overruns.load(std::memory_order_relaxed);
  p.faulted = hooks_->faulted.load(std::memory_order_relaxed);
  return p;
}

ArmRunSummary ArmProgram::Finish() {
  Stop();
  if (thread_.joinable()) thread_.join();
  if (driven_ && started_ && !cycles_stopped_) {
    cycles_stopped_ = true;
    backend_->StopCycles();
  }
  ArmRunSummary s;
  s.role = deployment_.role;
  s.architecture = deployment_.controller.architecture;
  s.local = Bound(deployment_.link.local, local_port());
  s.peer = deployment_.link.peer;
  s.cycles = loop_->cycle();
  s.clock = clock_->Summary();
  s.transitions.assign(hooks_->record_.begin(), hooks_->record_.begin() + hooks_->transitions_);
  s.transitions_dropped = hooks_->transitions_dropped_;
  s.time_linked = hooks_->time_linked_;
  s.ever_linked = hooks_->ever_linked_;
  s.packets_sent = link_->sent();
  s.send_errors = link_->send_errors();
  const PacketDecoder& dec = link_->decoder();
  s.packets_accepted = dec.count(PacketVerdict::kAccepted);
  s.packets_refused = dec.refused();
  for (int v = 1; v < static_cast<int>(PacketVerdict::kCount); ++v)
    if (dec.count(static_cast<PacketVerdict>(v)))
      s.refused_by_reason.emplace_back(ToString(static_cast<PacketVerdict>(v)), dec.count(static_cast<PacketVerdict>(v)));
  s.peer_restarts = dec.restarts();
  if (hooks_->rtt_.count() > 0) {
    s.rtt_median = hooks_->rtt_.Quantile(0.5);
    s.rtt_max = hooks_->rtt_.max();
  }
  s.passivity_controller = deployment_.controller.side.passivity.controller;
  if (const PassivityObserver* pc = side_->passivity()) {
    s.dissipated_total = 0.0;
    for (int j = 0; j < pc->dissipated().size(); ++j) {
      // A run that never cycled has no smallest W.
      s.min_observed.push_back(s.cycles ? hooks_->min_observed_(j) : std::numeric_limits<double>::quiet_NaN());
      s.dissipated.push_back(pc->dissipated()(j));
      s.dissipated_total += pc->dissipated()(j);
    }
  }
  s.faulted_cycles = loop_->faulted_cycles();
  s.first_fault = loop_->DescribeFirstFault();
  s.realtime_warning = realtime_report_.warning;
  if (const char* e = arm_event_.load()) s.arm_event = e;
  if (log_) {
    const LogWriterReport r = log_->Close();
    s.log_rows = r.written;
    s.log_dropped = r.dropped;
  }
  if (!deployment_.log.empty()) {
    const std::string path = (std::filesystem::path(deployment_.log) / kSummaryFile).string();
    WriteFileAtomically(path, s.Json() + "\n");
  }
  return s;
}

std::string ArmRunSummary::Text() const {
  std::string t = role + " (" + architecture + ", " + local + " <-> " + peer + "): " + std::to_string(cycles) + " cycles\n";
  t += "  loop: " + clock.Text() + "\n";
  t += "  link: " + std::to_string(transitions.size()) + " transitions, linked " + Fmt("%.3f", time_linked) + " s\n";
  for (const LinkTransition& x : transitions)
    t += std::string("    t = ") + Fmt("%.3f", x.t) + " s  " + ToString(x.from) + " -> " + ToString(x.to) +
         ", largest torque step " + Fmt("%.3g", x.max_torque_step) + " N m\n";
  t += "  packets: sent " + std::to_string(packets_sent) + " (" + std::to_string(send_errors) + " send errors), accepted " +
       std::to_string(packets_accepted) + ", refused " + std::to_string(packets_refused);
  for (const auto& [reason, n] : refused_by_reason) t += " [" + reason + " " + std::to_string(n) + "]";
  t += ", peer restarts " + std::to_string(peer_restarts) + "\n";
  t += rtt_median >= 0 ? "  round trip: median " + Fmt("%.3f", rtt_median * 1e3) + " ms, max " + Fmt("%.3f", rtt_max * 1e3) + " ms\n"
                       : std::string("  round trip: never measured\n");
  auto list = [](const std::vector<double>& v) {
    std::string l;
    for (std::size_t i = 0; i < v.size(); ++i) l += (i ? ", " : "") + Fmt("%.4g", v[i]);
    return l;
  };
  t += std::string("  passivity: controller ") + (passivity_controller ? "on" : "off") + "; smallest W per joint [J] " +
       list(min_observed) + "; dissipated " + Fmt("%.4g", dissipated_total) + " J (" + list(dissipated) + ")\n";
  t += "  faults: " + std::to_string(faulted_cycles) + " cycles" + (first_fault.empty() ? "" : "; first: " + first_fault) + "\n";
  t += "  log: " + std::to_string(log_rows) + " rows, " + std::to_string(log_dropped) + " dropped";
  if (!realtime_warning.empty()) t += "\n  realtime: " + realtime_warning;
  if (!arm_event.empty()) t += "\n  ended by the arm: " + arm_event;
  return t;
}

std::string ArmRunSummary::Json() const {
  auto num = [](double v) { return std::isfinite(v) ? Fmt("%.9g", v) : std::string("null"); };
  auto array = [&](const std::vector<double>& v) {
    std::string a = "[";
    for (std::size_t i = 0; i < v.size(); ++i) a += (i ? ", " : "") + num(v[i]);
    return a + "]";
  };
  std::string j = "{\"program\": \"s4c-arm\", \"role\": " + JsonString(role) + ", \"architecture\": " + JsonString(architecture) +
                  ", \"local\": " + JsonString(local) + ", \"peer\": " + JsonString(peer) + ", \"cycles\": " + std::to_string(cycles) +
                  ", \"clock\": " + clock.Json() + ", \"transitions\": [";
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    const LinkTransition& x = transitions[i];
    j += std::string(i ? ", " : "") + "{\"t\": " + num(x.t) + ", \"from\": \"" + ToString(x.from) + "\", \"to\": \"" + ToString(x.to) +
         "\", \"max_torque_step\": " + num(x.max_torque_step) + "}";
  }
  j += "], \"transitions_dropped\": " + std::to_string(transitions_dropped) + ", \"time_linked\": " + num(time_linked) +
       ", \"ever_linked\": " + (ever_linked ? "true" : "false") + ", \"packets\": {\"sent\": " + std::to_string(packets_sent) +
       ", \"send_errors\": " + std::to_string(send_errors) + ", \"accepted\": " + std::to_string(packets_accepted) +
       ", \"refused\": " + std::to_string(packets_refused) + ", \"refused_by_reason\": {";
  for (std::size_t i = 0; i < refused_by_reason.size(); ++i)
    j += std::string(i ? ", " : "") + JsonString(refused_by_reason[i].first) + ": " + std::to_string(refused_by_reason[i].second);
  j += "}, \"peer_restarts\": " + std::to_string(peer_restarts) + "}, \"rtt_median\": " + (rtt_median >= 0 ? num(rtt_median) : "null") +
       ", \"rtt_max\": " + (rtt_max >= 0 ? num(rtt_max) : "null") + ", \"passivity\": {\"controller\": " +
       (passivity_controller ? "true" : "false") + ", \"min_observed\": " + array(min_observed) +
       ", \"dissipated\": " + array(dissipated) + ", \"dissipated_total\": " + num(dissipated_total) + "}" +
       ", \"faulted_cycles\": " + std::to_string(faulted_cycles) +
       ", \"first_fault\": " + JsonString(first_fault) + ", \"log_rows\": " + std::to_string(log_rows) +
       ", \"log_dropped\": " + std::to_string(log_dropped) + ", \"realtime_warning\": " + JsonString(realtime_warning) +
       ", \"arm_event\": " + JsonString(arm_event) + "}";
  return j;
}

}  // namespace s4c::hw
