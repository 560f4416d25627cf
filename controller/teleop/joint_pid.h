#pragma once
// Joint-space PID with libbarrett's discretization (period T):
//   e_k = ref_k - fb_k
//   I_k = I_{k-1} + ki T e_{k-1}           (clamped to +-integrator_limit: anti-windup)
//   u_k = kp e_k + I_k + kd (e_k - e_{k-1}) / T,  saturated to +-output_limit.
// On the first step after Reset, e_{k-1} = e_k (no derivative kick, no integration).

#include <s4c/controller/common.h>

namespace s4c {

/// Gains and limits of a JointPid; every vector has one entry per joint.
struct PidGains {
  JointVector kp;                ///< [N m / rad]
  JointVector ki;                ///< [N m / (rad s)]
  JointVector kd;                ///< [N m s / rad]
  JointVector integrator_limit;  ///< |I| bound [N m]; +inf disables
  JointVector output_limit;      ///< |u| bound [N m] (libbarrett control_signal_limit); +inf disables

  /// The paper's Table II gains for J1-J4 (both arms), with the position-loop limits of the
  /// paper's group (50/80/50/30 N m) and the integrators bounded to the same values.
  static PidGains PaperTableII();

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("kp", &kp);                              // [N m / rad], one per joint
    a->Visit("ki", &ki);                              // [N m / (rad s)]
    a->Visit("kd", &kd);                              // [N m s / rad]
    a->Visit("integrator_limit", &integrator_limit);  // [N m]
    a->Visit("output_limit", &output_limit);          // [N m]
  }
  /// Throws FieldError naming the field if sizes differ from `dof` or a value is negative or NaN.
  void Validate(int dof) const;
};

class JointPid {
 public:
  /// Throws ConfigError if the gains are invalid or T <= 0.
  JointPid(const PidGains& gains, double T);
  int dof() const noexcept { return static_cast<int>(gains_.kp.size()); }
  const PidGains& gains() const noexcept { return gains_; }
  /// Clears the integrator and the error history. Real-time safe.
  void Reset() noexcept;
  /// One step from reference and feedback positions [rad]; writes u [N m]. Returns kLimit if
  /// the output saturated, kBadSize/kNotFinite on bad input (u zeroed). Real-time safe.
  Status Step(const JointVector& ref, const JointVector& fb, JointVector* u) noexcept;

 private:
  PidGains gains_;
  double T_;
  JointVector e_prev_, integral_;
  bool primed_ = false;
};

}  // namespace s4c
