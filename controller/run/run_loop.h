#pragma once
// RunLoop: the one control loop of s4c. It owns, for one arm or two, the cycle
//
//   hooks.BeforeCycle -> for each arm: backend Read -> link Receive -> controller Update ->
//   backend Write (or Hold after a fault) -> link Send -> hooks.AfterUpdate -> clock Tick ->
//   fault bookkeeping -> hooks.AfterCycle
//
// and the fault bookkeeping, written once: cycles with a fault, and the first fault (which arm,
// which fault at which joint, its cycle and time, and the last records before it). Scenarios are
// hooks around the loop (operator torque, hung weight, door latch, hand force, what to record),
// not loops of their own. Everything in Cycle is real-time safe: no allocation, no exceptions,
// no locks, no I/O (hooks follow the same rules unless their scenario says otherwise, as a
// scenario that renders key frames does).

#include <s4c/controller/run/clock.h>
#include <s4c/controller/run/controller.h>
#include <s4c/controller/run/link.h>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace s4c {

/// One arm of the loop: its backend and its controller (neither owned).
struct LoopArm {
  std::string name;                  ///< "leader", "follower", ...: names faults
  ArmBackend* backend = nullptr;
  Controller* controller = nullptr;
  /// Which side of the link this arm is (0 leader, 1 follower); -1: its index in the loop. A
  /// per-arm program's loop has one arm, which may be either side of its UDP link.
  int side = -1;
};

class RunLoop;

/// What a scenario does around the loop. Each is called once per cycle.
class LoopHooks {
 public:
  virtual ~LoopHooks() = default;
  /// Before the arms are read: inputs from outside the arms (operator, weights, latch).
  virtual void BeforeCycle(const RunLoop&) {}
  /// After every controller ran and its torque was written, before the clock ticks.
  virtual void AfterUpdate(const RunLoop&) {}
  /// After the clock ticked (the simulation has stepped): record the cycle.
  virtual void AfterCycle(const RunLoop&) {}
};

/// The first fault of a run, with the measured positions of every arm over the cycles up to it.
struct FirstFault {
  static constexpr int kHistory = 5;
  bool happened = false;
  int arm = -1;                 ///< index of the faulted arm; -1: the clock (e.g. unstable simulation)
  Fault fault = Fault::kNone;
  int joint = -1;               ///< 0-based; -1 when the fault concerns no joint
  std::uint64_t cycle = 0;      ///< index of the faulted cycle (0 = the first)
  double t = 0.0;               ///< measurement time of that cycle [s]
  Status clock_status = Status::kOk;  ///< what the clock returned in that cycle
  int history = 0;              ///< valid entries below, oldest first, the faulted cycle last
  std::array<double, kHistory> t_history{};
  std::array<std::array<JointVector, 2>, kHistory> q_history{};  ///< measured q of arms 0 and 1
};

class RunLoop {
 public:
  /// One or two arms (two: arm i's controller exchanges messages with arm 1 - i over `link`;
  /// one: with the peer at the far end of `link`, a process of its own, so the arm must name
  /// its side). `link` may be null. Throws ConfigError on a null backend or controller, a dof
  /// mismatch, more than two arms, a side outside 0..1, two arms on one side, or one arm on a
  /// link without a side.
  RunLoop(std::vector<LoopArm> arms, Clock& clock, Link* link = nullptr);

  /// Reads every backend and resets every controller at its state; clears the fault record and
  /// the cycle counter. Called by the constructor. Real-time safe.
  void Reset() noexcept;
  /// One control cycle (see the top of this file). Returns the worst Status of the cycle
  /// (controllers and clock). Real-time safe.
  Status Cycle(LoopHooks* hooks = nullptr) noexcept;
  /// Runs `cycles` cycles; `progress(done)` about every `progress_every` cycles (configure-time
  /// callers only: progress may print). Returns the worst Status seen.
  Status Run(std::uint64_t cycles, LoopHooks* hooks = nullptr,
             const std::function<void(std::uint64_t)>& progress = {}, std::uint64_t progress_every = 500);

  int arm_count() const noexcept { return static_cast<int>(arms_.size()); }
  const LoopArm& arm(int i) const noexcept { return arms_[i]; }
  /// This cycle's measurement, torque, outgoing message and controller status of arm i.
  const ArmState& state(int i) const noexcept { return slots_[i].state; }
  const JointVector& torque(int i) const noexcept { return slots_[i].tau; }
  const Message& sent(int i) const noexcept { return slots_[i].out; }
  Status status(int i) const noexcept { return slots_[i].status; }
  /// Whether arm i received a message this cycle.
  bool received(int i) const noexcept { return slots_[i].got; }
  /// The last message arm i received (this cycle's if received(i)); empty vectors before the
  /// first. What a side's log records as the other arm's state.
  const Message& last_received(int i) const noexcept { return slots_[i].in; }
  /// Status the clock returned in the last Tick.
  Status clock_status() const noexcept { return clock_status_; }
  /// Cycles completed since Reset.
  std::uint64_t cycle() const noexcept { return cycle_; }
  /// Cycles whose Status was kFault.
  std::uint64_t faulted_cycles() const noexcept { return faulted_cycles_; }
  const FirstFault& first_fault() const noexcept { return first_; }
  /// "follower: velocity limit at joint 4, t = 1.440 s (cycle 720); last records (t, q_0 - q_1
  /// per joint): ..." or "" without a fault; with the clock's Clock::DescribeFault when it has
  /// one ("clock: fault, t = 0.100 s (cycle 50); leader external joint torque at joint 2 is nan,
  /// ..."). Configure time (allocates).
  std::string DescribeFirstFault() const;
  Clock& clock() noexcept { return clock_; }
  const Clock& clock() const noexcept { return clock_; }

 private:
  struct Slot {
    ArmState state;
    JointVector tau;
    Message in, out;
    Status status = Status::kOk;
    bool got = false;
    int side = 0;  // the arm's side of the link
  };
  void Bookkeep(Status worst) noexcept;

  std::vector<LoopArm> arms_;
  Clock& clock_;
  Link* link_;
  std::vector<Slot> slots_;
  std::uint64_t cycle_ = 0, faulted_cycles_ = 0;
  Status clock_status_ = Status::kOk;
  FirstFault first_;
  // The last kHistory cycles' times and measured positions (ring), for the first fault's record.
  std::array<double, FirstFault::kHistory> ring_t_{};
  std::array<std::array<JointVector, 2>, FirstFault::kHistory> ring_q_{};
};

/// Joins Status values: the more severe wins (kOk < kBadSize < ... < kFault, enum order).
inline Status Worse(Status a, Status b) noexcept { return b > a ? b : a; }

}  // namespace s4c

namespace s4c {

class Log;

/// The channels an arm of a run loop records: what its controller saw and commanded. Channel
/// names are `<prefix>t`, `<prefix>q`, `<prefix>dq`, `<prefix>tau_cmd` (as the backend reports
/// the last command), `<prefix>tau` (the controller's output this cycle), `<prefix>status`.
struct ArmChannels {
  int t = -1, q = -1, dq = -1, tau_cmd = -1, tau = -1, status = -1;
  /// Adds the channels to `log` (before Reserve). Configure time.
  static ArmChannels Add(Log* log, const std::string& prefix, int dof);
  /// Records arm `i` of `loop` into the log's current row. Real-time safe.
  void Record(Log* log, const RunLoop& loop, int i) const noexcept;
};

}  // namespace s4c
