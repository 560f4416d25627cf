#include <s4c/hw/barrett/arm_barrett.h>

#include <s4c/hw/barrett/run_on_wam.h>
#include <s4c/hw/barrett/wam_backend.h>
#include <s4c/hw/barrett/wam_session.h>

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <thread>

namespace s4c::hw {

namespace {

// SIGINT and SIGTERM back to their default (end the process) while libbarrett blocks for the
// operator: its waits poll the safety module and never read the program's stop flag.
class DefaultStopSignals {
 public:
  DefaultStopSignals() {
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGINT, &dfl, &int_);
    sigaction(SIGTERM, &dfl, &term_);
  }
  ~DefaultStopSignals() {
    sigaction(SIGINT, &int_, nullptr);
    sigaction(SIGTERM, &term_, nullptr);
  }
  DefaultStopSignals(const DefaultStopSignals&) = delete;
  DefaultStopSignals& operator=(const DefaultStopSignals&) = delete;

 private:
  struct sigaction int_ {}, term_ {};
};

const char* LinkName(BarrettLink l) {
  switch (l) {
    case BarrettLink::kKey: return "on [Enter]";
    case BarrettLink::kStart: return "at start";
    case BarrettLink::kAuto: break;
  }
  return "by itself (relink: auto)";
}

class BarrettBackend final : public ArmProgramBackend, public WamCycleCallback {
 public:
  explicit BarrettBackend(const ArmProgramContext& c) : config_(c.deployment.barrett) {
    const Deployment& d = c.deployment;
    const int wam_dof = config_.ArmDof(d.leader());
    const int controlled = c.model.dof();
    if (controlled > wam_dof)
      throw ConfigError(d.file + ": barrett.dof: the controller's arm has " + std::to_string(controlled) + " joints, more than the " +
                        std::to_string(wam_dof) + "-DOF WAM's");
    BarrettArmConfig arm;
    WamSessionConfig& s = arm.session;
    s.config_file = config_.config;
    s.can_port = config_.BusPort();
    s.adapter.dof = wam_dof;
    s.adapter.controlled = controlled;
    for (int j = 0; j < config_.hold_kp.size(); ++j) s.adapter.hold_kp[j] = config_.hold_kp(j);
    for (int j = 0; j < config_.hold_kd.size(); ++j) s.adapter.hold_kd[j] = config_.hold_kd(j);
    s.wait_for_shift_activate = config_.wait_for_shift_activate;
    // The same limits the side's supervisor enforces (ArmProgram fills them the same way).
    arm.limits = d.safety;
    arm.limits.FillFrom(SupervisorConfig::FromModel(c.model));
    const WamSessionConfig session = SessionConfigFor(arm);
    {
      DefaultStopSignals dfl;
      session_ = std::make_unique<WamSession>(session);
    }
    arm_ = std::make_unique<WamBackend>(&session_->cycle());
    clock_ = std::make_unique<ExternalClock>(&session_->cycle());
    char b[256];
    std::snprintf(b, sizeof b, "%.1f N m at a motor, %.2f m/s", session.torque_fault, session.velocity_fault);
    describe_ = "barrett: " + std::to_string(wam_dof) + "-DOF WAM on " + config_.bus + " (" +
                (config_.config.empty() ? std::string("libbarrett's default config") : config_.config) + "), s4c commands J1-J" +
                std::to_string(controlled) + ", safety board faults at " + b + ", link " + LinkName(config_.link);
  }

  ~BarrettBackend() override {
    StopThreads();
    if (!wait_for_idle_) return;
    // libbarrett's wait, like its start-up waits, reads no stop flag: a second SIGINT there ends
    // the process, the arm in libbarrett's position hold, as when any libbarrett program is killed.
    DefaultStopSignals dfl;
    try {
      session_->Stop(true);
    } catch (...) {
    }
  }

  ArmBackend& arm() noexcept override { return *arm_; }
  Clock& clock() noexcept override { return *clock_; }
  std::string Describe() const override { return describe_; }
  bool drives_cycle() const noexcept override { return true; }

  void StartCycles(DrivenLoop* loop) override {
    loop_ = loop;
    if (config_.link == BarrettLink::kStart) loop_->RequestLink();
    session_->Connect(this);
    monitor_ = std::thread([this] {
      const WamEvent e = session_->Monitor(stop_monitor_);
      event_.store(static_cast<int>(e));
      if (e == WamEvent::kShiftIdle || e == WamEvent::kEStop) loop_->End(ToString(e));
    });
    if (config_.link == BarrettLink::kKey) {
      std::printf(">>> s4c: press [Enter] to ask to link.\n");
      std::fflush(stdout);
      keys_ = std::thread([this] { ReadKeys(); });
    }
  }

  void StopCycles() override {
    StopThreads();
    const auto e = static_cast<WamEvent>(event_.load());
    // After Shift-idle or an E-stop the pendant has already ended the session.
    const bool operator_stopped = e == WamEvent::kShiftIdle || e == WamEvent::kEStop;
    session_->Stop(false);
    // The wait for Shift-idle comes after the summary is written (the destructor), so that
    // the run's record does not depend on how the operator ends the session.
    wait_for_idle_ = config_.wait_for_shift_activate && !operator_stopped;
  }

  // On libbarrett's execution-manager thread, inside WamAdapter::operate.
  void RunCycle() noexcept override { loop_->RunCycle(); }

 private:
  void StopThreads() {
    stop_monitor_.store(true);
    if (monitor_.joinable()) monitor_.join();
    if (keys_.joinable()) keys_.join();
  }

  // Each line on stdin asks to link; polled, so that StopThreads can end it.
  void ReadKeys() {
    char buffer[256];
    while (!stop_monitor_.load()) {
      pollfd p{STDIN_FILENO, POLLIN, 0};
      const int r = poll(&p, 1, 100);
      if (r <= 0) continue;
      const ssize_t n = read(STDIN_FILENO, buffer, sizeof buffer);
      if (n <= 0) return;  // stdin closed: no more keys
      for (ssize_t i = 0; i < n; ++i)
        if (buffer[i] == '\n') {
          loop_->RequestLink();
          std::printf(">>> s4c: link requested.\n");
          std::fflush(stdout);
        }
    }
  }

  BarrettBackendConfig config_;
  std::unique_ptr<WamSession> session_;
  std::unique_ptr<WamBackend> arm_;
  std::unique_ptr<ExternalClock> clock_;
  std::string describe_;
  DrivenLoop* loop_ = nullptr;
  std::thread monitor_, keys_;
  std::atomic<bool> stop_monitor_{false};
  bool wait_for_idle_ = false;  // set by StopCycles: the destructor asks for Shift-idle
  std::atomic<int> event_{static_cast<int>(WamEvent::kNone)};
};

}  // namespace

std::unique_ptr<ArmProgramBackend> MakeBarrettBackend(const ArmProgramContext& context) {
  return std::make_unique<BarrettBackend>(context);
}

}  // namespace s4c::hw
