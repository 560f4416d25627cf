#pragma once
// The identification experiment of the paper's Sections III-C and IV-B, run against the
// simulated plant exactly as on the real WAM: excite the arm along an optimized Fourier
// trajectory tracked by joint PID plus nominal gravity compensation, log what a WAM logs,
// process offline (central differences, zero-phase Butterworth, trimming), estimate (OLS and
// the physically feasible estimate) and validate on random trajectories (NRMSE per joint).

#include <s4c/controller/ident/estimation.h>
#include <s4c/controller/ident/excitation.h>
#include <s4c/controller/ident/signal.h>
#include <s4c/controller/run/log.h>
#include <s4c/sim/world.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace s4c::scenarios {


/// Offline processing, as the paper's group's (defaults: 3rd-order Butterworth at 2.5 Hz,
/// first 3 s and last 1 s trimmed).
struct ProcessingOptions {
  int filter_order = 3;
  double cutoff_hz = 2.5;
  double trim_start = 3.0;  ///< [s]
  double trim_end = 1.0;    ///< [s]
  /// "measured": q, dq and commanded torque as the WAM reports them, ddq by central
  /// differences of dq, all filtered. "truth": the sim's exact state, acceleration and applied
  /// torque, unfiltered (checks the estimation chain itself).
  std::string source = "measured";
  void Validate() const;
};

/// Processed samples (rows) x joints (columns).
struct IdentData {
  Eigen::MatrixXd q, dq, ddq, tau;
  /// The zero-phase low-pass the measured torque went through. StackBaseRegressor passes every
  /// regressor column through it too (parallel filtering, Gautier 1997): the Coulomb columns
  /// sign(dq) switch sharply at each velocity reversal while the filtered torque ramps through
  /// it, and without the same filter on both the fit reads that ramp as viscous friction.
  /// Empty for the sim's exact signals.
  std::optional<IirFilter> parallel_filter;
  int samples() const { return static_cast<int>(q.rows()); }
};

/// The log of an identification run, one row per control cycle: channels `t`, `q`, `dq` and
/// `tau` (the command as the drives took it) as a WAM logs them, and the sim's truth `q_true`,
/// `dq_true`, `ddq_true` (at the period's start), `tau_applied`, `tau_contact_true`.
/// `run` names the run and `duration` is its length [s] (< 0: rows x 2 ms) for the up-front
/// refusal of a log that would not fit (ReserveLog in scenarios/memory.h).
Log MakeIdentLog(int dof, std::size_t rows, const std::string& run = "identification", double duration = -1);

/// Tracks `trajectory` on arm `arm` of `world` for `duration` seconds through the run loop (the
/// other arms hold still) and logs every cycle (MakeIdentLog). Throws if the arm faults.
Log CollectLog(sim::World& world, const std::string& arm, const FourierTrajectory& trajectory, double duration);

/// Processes a log sampled every `period` seconds. Throws ConfigError on NaN data or a log
/// shorter than the trim.
IdentData Process(const Log& log, double period, const ProcessingOptions& options);

/// Stacks the base regressor and torques of `data` (rows: sample-major, joint-minor).
void StackBaseRegressor(Regressor& regressor, const BaseParameters& base, const IdentData& data,
                        Eigen::MatrixXd* W_b, Eigen::VectorXd* tau);

/// NRMSE per joint [%] (docs/reports.md) of the prediction W_b pi_b against the measured tau.
JointVector TorqueNrmse(const Eigen::MatrixXd& W_b, const Eigen::VectorXd& tau, const Eigen::VectorXd& pi_b, int dof);

struct IdentificationConfig {
  std::string scene = "scenes/teleop.yaml";
  std::string arm = "leader";
  RegressorOptions regressor;
  ExcitationOptions excitation;
  double duration = 60.0;             ///< excitation length [s]
  int validation_trajectories = 5;
  double validation_duration = 24.0;  ///< [s]: trim + one 20 s period
  ProcessingOptions processing;
  bool ideal_plant = false;           ///< rigid body + viscous friction only: no armature, dry friction, quantization, noise
  bool feasible = true;
  unsigned seed = 1;
  /// Throws FieldError naming the field (lengths that do not outlast the trims, no validation
  /// trajectory, an optimizer without a budget) or ConfigError from ProcessingOptions.
  void Validate() const;
};

struct ValidationRun {
  JointVector nrmse_ols, nrmse_feasible;  ///< [%] per joint
  IdentData data;
  Eigen::VectorXd tau, predicted_ols;     ///< stacked, for plots
};

struct IdentificationResult {
  std::string arm, robot, fingerprint, urdf;
  RegressorOptions regressor_options;
  BaseParameters base;
  ExcitationResult excitation;
  OlsResult ols;
  FeasibleResult feasible;
  bool has_feasible = false;
  Eigen::VectorXd pi_true_b;               ///< base parameters of the simulated plant's rigid body + friction
  std::vector<ValidationRun> validation;
  int excitation_samples = 0;
  double ols_seconds = 0;
  double ols_mass_matrix_not_pd_fraction = 0;  ///< of 10,000 random poses
  double feasible_mass_matrix_not_pd_fraction = 0;
  Eigen::VectorXd feasible_pseudo_inertia_min_eigenvalues;
  IdentificationConfig config;
};

/// The whole experiment for one arm. `progress(fraction, stage)` reports what it is doing and
/// about how much of the work is done (0..1, by the expected time of each stage).
IdentificationResult RunIdentification(const IdentificationConfig& config,
                                       const std::function<void(double, const std::string&)>& progress = {});

/// The standard parameters of the simulated plant's arm that identification should find:
/// the URDF's rigid body plus the plant's friction and armature (as far as the options carry them).
Eigen::VectorXd PlantStandardParameters(const Regressor& regressor, const ArmPlant& plant);

/// Fraction of `poses` random configurations (within the joint limits) where M(q) is not
/// positive definite for `params`.
double MassMatrixNotPdFraction(const RobotModel& model, const DynamicParameters& params, int poses, unsigned seed);

}  // namespace s4c::scenarios
