#pragma once
// The seam between the controller library and a robot: what a backend (the MuJoCo sim in sim/,
// libbarrett in hw/) offers an arm's controller each 2 ms cycle. A controller written against
// this interface cannot tell the sim from the hardware.
//
// Cycle contract (ros2_control style read / update / write):
//   1. Read(&state)   — the measurement of this cycle;
//   2. the controller computes its torque from `state` (no backend calls in between);
//   3. Write(tau)     — the torque to hold for the next control period.
// A backend that faults (or is told to) holds the arm safely: zero torque plus damping in the
// sim, gravity hold on the hardware.

#include <s4c/controller/common.h>

namespace s4c {

/// What an arm reports each cycle, as a WAM reports it.
struct ArmState {
  double t = 0.0;            ///< time of the measurement [s]
  JointVector q;             ///< joint positions at encoder resolution [rad]
  JointVector dq;            ///< velocity: backward difference of q, 180 rad/s low-pass [rad/s]
  JointVector tau_cmd;       ///< torque commanded in the previous cycle, as sent to the drives [N m]
  std::uint64_t cycle = 0;   ///< cycle counter since start
  Status status = Status::kOk;

  /// An all-zero state for a `dof`-joint arm.
  static ArmState Zero(int dof) {
    ArmState s;
    s.q.setZero(dof);
    s.dq.setZero(dof);
    s.tau_cmd.setZero(dof);
    return s;
  }
};

/// A robot arm as the controller sees it. Implementations: sim::SimArm, hw::WamBackend.
class ArmBackend {
 public:
  virtual ~ArmBackend() = default;
  /// Number of controlled joints.
  virtual int dof() const noexcept = 0;
  /// Control period [s] (0.002 for a WAM).
  virtual double period() const noexcept = 0;
  /// Latest measurement. Real-time safe.
  virtual Status Read(ArmState* state) noexcept = 0;
  /// Torque [N m] (size dof) to apply until the next Write; the backend saturates and
  /// quantizes it as the drives do. A non-finite or wrong-size torque makes the arm hold.
  /// Real-time safe.
  virtual Status Write(const JointVector& tau) noexcept = 0;
  /// Stop commanding torque and hold safely until Resume(). Real-time safe.
  virtual void Hold() noexcept = 0;
  /// Leave the hold state. Real-time safe.
  virtual void Resume() noexcept = 0;
  /// True while holding.
  virtual bool holding() const noexcept = 0;
};

}  // namespace s4c
