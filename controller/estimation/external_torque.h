#pragma once
// Sensorless external-torque estimation (the paper's Section III-D).
//
// Sign convention (one for the whole library): every arm estimates
//   tau_ext_hat = tau_cmd - model(q, dq, alpha ddq_hat)                    (eq. 23 / 27)
// i.e. the torque the arm exerts on its surroundings beyond what its own dynamics need. On the
// follower in contact this is the environment torque tau_e; on the leader, pushed by the
// operator, it is minus the operator's torque, so tau_h_hat = -tau_ext_hat(leader). A
// transparent system in steady hard contact gives tau_h_hat = tau_e_hat.
//
// Real-time safe after construction: no allocation, noexcept, outputs checked finite.

#include <s4c/controller/estimation/filters.h>
#include <s4c/controller/model/dynamics.h>
#include <s4c/controller/serialize.h>

#include <array>

namespace s4c {

/// Acceleration from the reported velocity: the paper's group's filtered derivative,
/// H(s) = a s / (s + a) (a = 25 rad/s), then a first-order low-pass at `low_pass` rad/s (50).
struct AccelerationEstimatorConfig {
  double derivative_bandwidth = 25.0;  ///< [rad/s]
  double low_pass = 50.0;              ///< [rad/s]

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("derivative_bandwidth", &derivative_bandwidth);  // a [rad/s]
    a->Visit("low_pass", &low_pass);                          // [rad/s]
  }
  /// Throws FieldError on a bandwidth that is not > 0.
  void Validate() const;
};

class AccelerationEstimator {
 public:
  AccelerationEstimator(const AccelerationEstimatorConfig& config, double period, int dof);
  /// Starts from rest at velocity dq. Real-time safe.
  void Reset(const JointVector& dq) noexcept;
  /// Feeds this cycle's velocity; returns the acceleration estimate [rad/s^2]. Real-time safe.
  const JointVector& Step(const JointVector& dq) noexcept;

 private:
  FirstOrderFilter derivative_, low_pass_;
};

/// Which estimator an arm side runs.
enum class EstimatorKind { kInverseDynamics, kMomentumObserver };
/// "inverse_dynamics" (eq. 23) or "momentum_observer".
constexpr std::array<EnumName<EstimatorKind>, 2> NamesOf(EstimatorKind) {
  return {{{EstimatorKind::kInverseDynamics, "inverse_dynamics"}, {EstimatorKind::kMomentumObserver, "momentum_observer"}}};
}

struct EstimatorConfig {
  EstimatorKind kind = EstimatorKind::kInverseDynamics;
  double acceleration_scale = 0.25;     ///< alpha: the model sees alpha * ddq_hat
  AccelerationEstimatorConfig acceleration;
  double output_low_pass = 180.0;       ///< [rad/s]; 0 disables
  double observer_gain = 50.0;          ///< momentum observer bandwidth K_O [1/s]

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("kind", &kind);                              // inverse_dynamics or momentum_observer
    a->Visit("acceleration_scale", &acceleration_scale);  // alpha, 0..1
    a->Visit("acceleration", &acceleration);              // the acceleration estimate's filters
    a->Visit("output_low_pass", &output_low_pass);        // [rad/s]; 0 disables
    a->Visit("observer_gain", &observer_gain);            // K_O [1/s]
  }
  /// Throws FieldError naming the field.
  void Validate() const;
};

/// eq. 23 with the acceleration estimate, or a generalized-momentum observer that needs no
/// acceleration: with p = M(q) dq and bias = C dq + g + drive terms,
///   r = K_O (p - p(0) - integral(tau_cmd + dM/dt dq - bias + r)),
/// so that dr/dt = K_O (-tau_ext - r): r follows -tau_ext through a first-order lag of
/// bandwidth K_O, and -r is reported, keeping the sign convention above.
class ExternalTorqueEstimator {
 public:
  /// `params` are the identified parameters the arm's controller uses.
  ExternalTorqueEstimator(const RobotModel& model, const DynamicParameters& params,
                          const EstimatorConfig& config, double period);
  /// Restarts at state (q, dq), at rest. Real-time safe.
  /// Returns the mass matrix's status (not kOk: the observer's initial momentum is not set).
  Status Reset(const JointVector& q, const JointVector& dq) noexcept;
  /// One cycle from the measured state and the torque commanded last cycle. Real-time safe.
  Status Update(const JointVector& q, const JointVector& dq, const JointVector& tau_cmd) noexcept;
  const JointVector& tau_ext() const noexcept { return tau_ext_; }
  /// The acceleration estimate of this cycle (unscaled) [rad/s^2].
  const JointVector& ddq() const noexcept { return ddq_; }
  /// The model torque Y_b(q, dq, alpha ddq_hat) pi_b of this cycle (the momentum observer
  /// forms it as M(q) alpha ddq_hat + bias(q, dq)). Never null.
  const JointVector& model_torque() const noexcept { return model_tau_; }

 private:
  const RobotModel& model_;
  const DynamicParameters& params_;
  EstimatorConfig config_;
  double T_;
  DynamicsWorkspace ws_;
  AccelerationEstimator acceleration_;
  FirstOrderFilter output_;
  bool filter_output_;
  JointVector ddq_, model_tau_, raw_, tau_ext_, zero_;
  // Momentum observer state.
  JointMatrix M_, M_prev_;
  JointVector p0_, integral_, r_, bias_, coriolis_;
  bool primed_ = false;
};

}  // namespace s4c
