#pragma once
// Fixed-size per-cycle records of one arm, preallocated before the run and written out after
// it, so that recording costs no allocation and no I/O in the loop.

#include <s4c/controller/backend.h>

#include <string>
#include <vector>

namespace s4c::sim {

class SimArm;

/// One control cycle of one arm: what the controller saw and commanded, and the sim's truth.
struct ArmRecord {
  double t = 0.0;
  JointVector q, dq, tau_cmd;           ///< as reported to the controller
  JointVector tau;                      ///< the controller's output this cycle
  JointVector q_true, dq_true;          ///< true state (scoring only)
  JointVector tau_applied;              ///< what the drives applied (saturated, quantized, noise)
  JointVector tau_contact_true;         ///< joint torques of the contact forces
  Status status = Status::kOk;
};

class ArmRecorder {
 public:
  /// Reserves `capacity` cycles for an arm with `dof` joints.
  ArmRecorder(std::string name, int dof, size_t capacity);
  /// Appends one cycle; beyond capacity it counts the dropped cycle instead. Real-time safe.
  void Record(const ArmState& state, const JointVector& tau, const SimArm& arm,
              Status status) noexcept;
  size_t size() const noexcept { return size_; }
  size_t dropped() const noexcept { return dropped_; }
  const ArmRecord& operator[](size_t i) const noexcept { return records_[i]; }
  const std::string& name() const noexcept { return name_; }
  int dof() const noexcept { return dof_; }

  /// Writes the records as CSV (one row per cycle; columns t, q1.., dq1.., ...). Throws
  /// s4c::Error naming the path if it cannot be written.
  void WriteCsv(const std::string& path) const;

 private:
  std::string name_;
  int dof_;
  std::vector<ArmRecord> records_;
  size_t size_ = 0, dropped_ = 0;
};

}  // namespace s4c::sim
