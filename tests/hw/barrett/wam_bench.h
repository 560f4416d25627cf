#pragma once
// A WamAdapter<DOF> on a hand-stepped libbarrett graph, for tests without an arm: ExposedOutput
// systems stand in for the Wam's jpOutput, jvOutput and gravity torque, a sink system pulls the
// adapter's torque (as the Wam's torque sum would), and systems::ManualExecutionManager runs
// one execution cycle per Step(). C++14-clean, so the C++17 tests use it too.

#include <s4c/hw/barrett/wam_cycle.h>

#include <memory>

namespace s4c {
namespace hw {

class WamBench {
 public:
  /// Throws what WamAdapter's constructor throws. `time` may be null (the monotonic clock).
  WamBench(const WamAdapterConfig& config, WamCycle* io, WamCycleCallback* callback, WamTimeSource* time,
           double period = 0.002);
  ~WamBench();
  /// The arm's measurement for the next cycles (dof values each; null leaves one unchanged).
  void SetInputs(const double* q, const double* dq, const double* gravity);
  /// One execution cycle (runExecutionCycle).
  void Step();
  /// The torque the adapter output in the last cycle, as the sink read it [N m].
  double torque(int j) const;
  /// Cycles the sink has seen with a defined torque.
  int sink_cycles() const;
  /// The execution manager's period [s].
  double period() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hw
}  // namespace s4c
