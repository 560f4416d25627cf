#pragma once
// The per-arm program's core: one arm side (leader or follower) from a deployment file, its
// UDP end of the link, the real-time clock, the run loop with one arm on a real-time thread,
// the per-cycle log through the lock-free queue, and the summary. What drives the arm is a
// backend plugged in at start (ArmProgramBackend): `s4c-arm` plugs in the simulated arm
// (hw/sim_backend.h, MuJoCo), a hardware program its own; this library links neither MuJoCo
// nor OSMesa.
//
// Threads: Start() spawns the real-time thread, which sets itself up (hw/realtime_setup.h), and
// runs RunLoop::Cycle until Stop() or the deployment's duration; it records each cycle into
// the log queue and publishes a few atomics (Progress) for an ordinary thread to print. The
// log's writer thread is created before it. Finish() joins both and returns the summary.
// A backend whose arm drives the cycle (drives_cycle(): libbarrett's execution manager calls
// the loop every 2 ms) gets no thread and no RealTimeClock ticks from the program: Start()
// hands it a DrivenLoop, whose RunCycle it calls from its own real-time thread; the clock only
// observes those cycles for the summary's timing.

#include <s4c/controller/model/robot_model.h>
#include <s4c/controller/run/run_loop.h>
#include <s4c/controller/teleop/arm_side.h>
#include <s4c/hw/deployment.h>
#include <s4c/hw/log_queue.h>
#include <s4c/hw/realtime_clock.h>
#include <s4c/hw/realtime_setup.h>
#include <s4c/hw/udp_link.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace s4c::hw {

/// What the program core hands a backend to build itself with.
struct ArmProgramContext {
  const Deployment& deployment;
  const RobotModel& model;  ///< the controller's model of this arm (from the arm file)
  const ArmSide& side;      ///< this side (its link life, e.g. for an operator that starts once linked)
  RealTimeClock& clock;     ///< the deadline clock; a self-paced backend's clock() waits on it
};

/// What the program hands a backend that drives the cycle (ArmProgramBackend::drives_cycle).
class DrivenLoop {
 public:
  /// One loop cycle (hooks, log row, progress); once the run is over (Stop, the deployment's
  /// duration, End) it runs no controller and makes the arm hold instead. From the backend's
  /// real-time thread only; real-time safe.
  virtual void RunCycle() noexcept = 0;
  /// Ends the run for a reason of the arm's (`event`: a static string, e.g. "Shift-idle",
  /// "E-stop"; written to the summary as arm_event). Any thread.
  virtual void End(const char* event) noexcept = 0;
  /// As ArmProgram::RequestLink (e.g. an operator's key press). Any thread.
  virtual void RequestLink() noexcept = 0;

 protected:
  ~DrivenLoop() = default;
};

/// A backend of the per-arm program: the arm, the loop's clock, and what acts around the loop.
class ArmProgramBackend {
 public:
  virtual ~ArmProgramBackend() = default;
  virtual ArmBackend& arm() noexcept = 0;
  /// The clock the loop ticks: the sim's steps its world one period, then waits on the
  /// deadline clock.
  virtual Clock& clock() noexcept = 0;
  /// Hooks around the loop (operator torque, weights), or null. Real-time rules.
  virtual LoopHooks* hooks() noexcept { return nullptr; }
  /// Columns this backend adds to each log row (e.g. the simulated truth), and their values
  /// this cycle (`values` has room for them). Record is real-time safe.
  virtual std::vector<std::string> ExtraColumns() const { return {}; }
  virtual void RecordExtra(const RunLoop&, double* /*values*/) const noexcept {}
  /// One line for the start message ("sim: scene ..., operator free_motion ...").
  virtual std::string Describe() const = 0;

  /// Whether the arm drives the cycle (the backend calls DrivenLoop::RunCycle each period from
  /// a thread of its own); false: the program's real-time thread runs the loop on clock().
  virtual bool drives_cycle() const noexcept { return false; }
  /// drives_cycle only: starts calling `loop` once per cycle (the loop has been reset on the
  /// arm's state just before). Configure time; may throw.
  virtual void StartCycles(DrivenLoop* /*loop*/) {}
  /// drives_cycle only: no RunCycle runs or follows once it returns, and the arm is left safe.
  /// Called once, by Finish, from an ordinary thread; may block (e.g. for the operator).
  virtual void StopCycles() {}
};

using ArmBackendFactory = std::function<std::unique_ptr<ArmProgramBackend>(const ArmProgramContext&)>;

/// One link-state transition of the run.
struct LinkTransition {
  double t = 0.0;           ///< [s], loop time of the cycle it happened in
  LinkState from = LinkState::kSync, to = LinkState::kSync;
  /// The largest per-cycle torque step max_j |tau_j(k) - tau_j(k-1)| [N m] from this transition
  /// until the next one or 20 ms after it (the jump the transition itself causes).
  double max_torque_step = 0.0;
};

/// What a run was: printed and written as summary.json at exit.
struct ArmRunSummary {
  std::string role, architecture, local, peer;
  std::uint64_t cycles = 0;
  RealTimeSummary clock;
  std::vector<LinkTransition> transitions;
  std::uint64_t transitions_dropped = 0;  ///< beyond the record's capacity
  double time_linked = 0.0;               ///< [s] in kLinked
  bool ever_linked = false;
  std::uint64_t packets_sent = 0, send_errors = 0, packets_accepted = 0, packets_refused = 0, peer_restarts = 0;
  std::vector<std::pair<std::string, std::uint64_t>> refused_by_reason;  ///< nonzero reasons only
  double rtt_median = -1, rtt_max = -1;   ///< [s]; negative: never measured
  /// The passivity observer at this side (controller/teleop/passivity.h): whether its
  /// controller was on, the smallest W per joint over the run [J] (negative: the channel gave
  /// out more than it was given there), and the energy the controller dissipated [J].
  bool passivity_controller = false;
  std::vector<double> min_observed, dissipated;
  double dissipated_total = 0.0;
  std::uint64_t faulted_cycles = 0;
  std::string first_fault;                ///< "" without a fault
  std::uint64_t log_rows = 0, log_dropped = 0;
  std::string realtime_warning;           ///< the setup's refusals ("" when granted)
  std::string arm_event;                  ///< what of the arm's ended the run (DrivenLoop::End), "" if none
  /// One printable paragraph.
  std::string Text() const;
  std::string Json() const;
};

/// Snapshot for progress lines, written by the real-time thread (relaxed atomics).
struct ArmProgress {
  std::uint64_t cycles = 0;
  LinkState state = LinkState::kSync;
  double coupling = 0, rtt = -1, max_lateness = 0;
  std::uint64_t overruns = 0;
  bool faulted = false;
};

class ArmProgram {
 public:
  /// Loads the arm, its parameters and the controller, binds the link, builds the backend.
  /// Throws ConfigError naming the deployment file's field on sizes that do not fit the arm.
  ArmProgram(const Deployment& deployment, const ArmBackendFactory& backend);
  ~ArmProgram();
  ArmProgram(const ArmProgram&) = delete;
  ArmProgram& operator=(const ArmProgram&) = delete;

  /// "leader: 4c-DC on 127.0.0.1:15001, peer 127.0.0.1:15002; <backend>"
  std::string StartLine() const;
  int local_port() const noexcept { return link_->local_port(); }
  /// Sets the peer (e.g. once the other side's port is known). Before Start only.
  void SetPeer(const std::string& peer);
  /// Asks the side to link (relink: request). Any thread.
  void RequestLink() noexcept { request_.store(true, std::memory_order_relaxed); }

  /// Starts the log writer and the real-time thread. Once.
  void Start();
  /// Asks the real-time thread to stop after its current cycle. Any thread, async-signal-safe.
  void Stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  /// Whether the real-time thread has ended (duration reached, stopped, or, for a backend that
  /// drives the cycle, the run is over).
  bool done() const noexcept { return done_.load(std::memory_order_acquire); }
  ArmProgress Progress() const noexcept;
  /// Stops, joins, closes the log, writes summary.json into the log folder; returns the summary.
  ArmRunSummary Finish();

  const ArmSide& side() const noexcept { return *side_; }
  const Deployment& deployment() const noexcept { return deployment_; }
  /// The log's column names, in order.
  const std::vector<std::string>& columns() const noexcept { return columns_; }

 private:
  class Hooks;
  class Driven;
  void RunRealTime() noexcept;

  Deployment deployment_;
  std::unique_ptr<RobotModel> model_;
  DynamicParameters params_;
  std::unique_ptr<Controller> controller_;
  ArmSide* side_ = nullptr;
  std::unique_ptr<UdpLink> link_;
  std::unique_ptr<RealTimeClock> clock_;
  std::unique_ptr<RealTimeSetup> setup_;  // built (validated) here, applied by the real-time thread
  std::unique_ptr<ArmProgramBackend> backend_;
  std::unique_ptr<RunLoop> loop_;
  std::unique_ptr<Hooks> hooks_;
  std::unique_ptr<Driven> driven_;  // drives_cycle backends only
  std::unique_ptr<LogWriter> log_;
  std::vector<std::string> columns_;
  std::thread thread_;
  RealTimeReport realtime_report_;
  std::atomic<bool> stop_{false}, done_{false}, request_{false}, started_{false};
  std::atomic<const char*> arm_event_{nullptr};
  bool cycles_stopped_ = false;  // StopCycles called
};

/// The log's file and the summary's in the log folder.
inline constexpr const char* kSideLogFile = "side.csv";
inline constexpr const char* kSummaryFile = "summary.json";

/// The `s4c-arm` command line with the backends a program offers ("sim" -> factory) and, if
/// given, a `score` subcommand. Returns the exit code. Prints errors; never throws.
int ArmMain(int argc, char** argv, const std::vector<std::pair<std::string, ArmBackendFactory>>& backends,
            const std::function<int(const std::vector<std::string>&)>& score = {});

}  // namespace s4c::hw
