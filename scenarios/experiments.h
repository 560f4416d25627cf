#pragma once
// The transparency experiments of the paper's Section IV-D (after Aliaga et al. 2004), with
// the project's metric definitions (docs/reports.md):
//  - free motion: known torques drive the leader (the "operator", exact in the sim), the
//    follower moves in free space; position tracking NRMSE(q_f, q_l) and leader impedance
//    RMS(tau_h_hat) / RMS(q_l - q_l(0));
//  - hard contact: calibrated weights on the leader's tool, the follower's flange on a kitchen
//    scale; force tracking NRMSE(tau_e_hat, tau_h_hat) and maximum transmittable impedance
//    Z11 = RMS(tau_h_hat) / RMSE(q_l - q_f);
//  - estimation error NRMSE(tau_ext_hat, tau_ext_true) per arm.
// Scenario files (scenarios/*.yaml) hold the settings; LoadExperiment reads them.

#include <s4c/controller/run/log.h>
#include <s4c/scenarios/bilateral.h>
#include <s4c/scenarios/cycle_observer.h>
#include <s4c/scenarios/scoring.h>

#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace s4c::scenarios {

enum class ExperimentKind { kFreeMotion, kHardContact };
/// "free_motion" or "hard_contact".
constexpr std::array<EnumName<ExperimentKind>, 2> NamesOf(ExperimentKind) {
  return {{{ExperimentKind::kFreeMotion, "free_motion"}, {ExperimentKind::kHardContact, "hard_contact"}}};
}

/// Whose protocol a scenario file follows: the project's own (its first scenario files) or the
/// paper's group's (as their code runs it). The paper's claims are compared on the group's.
enum class Protocol { kProject, kGroup };
constexpr std::array<EnumName<Protocol>, 2> NamesOf(Protocol) {
  return {{{Protocol::kProject, "project"}, {Protocol::kGroup, "group"}}};
}

/// The unit of hard_contact.weights: kilograms, or pounds as the group's weights are marked.
enum class MassUnit { kKilogram, kPound };
constexpr std::array<EnumName<MassUnit>, 2> NamesOf(MassUnit) {
  return {{{MassUnit::kKilogram, "kg"}, {MassUnit::kPound, "lb"}}};
}
constexpr double kKilogramsPerPound = 0.45359237;  // exact, by definition of the pound

struct ExperimentConfig {
  std::string file;                  ///< the scenario file (for messages)
  std::string name;
  ExperimentKind kind = ExperimentKind::kFreeMotion;
  Protocol protocol = Protocol::kProject;
  std::string scene = "scenes/teleop.yaml";
  std::string camera = "overview";   ///< the scene camera of the trials' renders
  double duration = 10.0;            ///< per trial [s]
  JointVector start;                 ///< both arms start here [rad]
  int trials = 3;
  /// The architectures to run (NamesOf(Architecture)), each with the settings of `bilateral`.
  std::vector<std::string> controllers{"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"};
  /// Both arm sides (ArmSideConfig: Cf, gains, estimator, ...), the link, which identified
  /// parameters; the architecture is set per controller (MakeBilateralConfig).
  BilateralConfig bilateral;
  unsigned seed = 1;
  // Free motion: operator torque A_j sin(2 pi f_j t + phase), one amplitude row per magnitude.
  std::vector<JointVector> amplitudes;  ///< [N m]
  JointVector frequencies;              ///< [Hz]
  /// The phase of trial t at joint j is t phase_per_trial + j phase_per_joint [rad]: trials of the
  /// project's protocol differ by phase; the group's start every trial at zero phase.
  double phase_per_trial = 0.7, phase_per_joint = 1.3;
  // Hard contact: weights on the leader.
  std::vector<double> weights;          ///< one per magnitude, in weight_unit; each <= the 4 kg payload
  MassUnit weight_unit = MassUnit::kKilogram;
  std::string weight_link = "wam_tool";
  Eigen::Vector3d weight_offset{0, 0, 0.04};  ///< weight centre in the link frame [m]
  double analysis_start = 0.5;          ///< metrics from this time on [s]
  double steady_start = 0.6;            ///< hard contact: Z11 over t >= steady_start * duration
  double load_time = 2.0;               ///< hard contact: the weight is hung on over this time [s]
  /// Not a file key: `s4c evaluate --group-logs DIR` sets it, and every trial then also writes
  /// the leader's side in the paper's group's log layout to DIR/<name>_m<M>_t<T>_u<N>
  /// (group_log.h), for `s4c replay`.
  std::string group_log_dir;

  /// A scenario file (scenarios/free_motion.yaml, hard_contact.yaml). The block of the other
  /// kind is not allowed.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("kind", &kind, kRequired);           // free_motion or hard_contact
    a->Visit("protocol", &protocol);              // project (default) or group
    a->Visit("scene", &scene);                    // scene file, relative to models/
    a->Visit("camera", &camera);                  // scene camera of the renders
    a->Visit("duration", &duration, kRequired);   // per trial [s]
    a->Visit("trials", &trials);                  // per magnitude
    a->Visit("analysis_start", &analysis_start);  // [s]
    SerializeCommon(a);
    if (kind == ExperimentKind::kFreeMotion) {
      a->VisitBlock("free_motion", [this](auto* b) {
        b->Visit("amplitudes", &amplitudes, kRequired);    // [N m], J1..J4, one row per magnitude
        b->Visit("frequencies", &frequencies, kRequired);  // [Hz], J1..J4
        b->Visit("phase_per_trial", &phase_per_trial);     // [rad] added per trial
        b->Visit("phase_per_joint", &phase_per_joint);     // [rad] added per joint
      }, kRequired);
    } else {
      a->VisitBlock("hard_contact", [this](auto* b) {
        b->Visit("weights", &weights, kRequired);    // one per magnitude, in weight_unit
        b->Visit("weight_unit", &weight_unit);       // kg (default) or lb
        b->Visit("weight_link", &weight_link);       // leader link the weight hangs on
        b->Visit("weight_offset", &weight_offset);   // [m], weight centre in that link's frame
        b->Visit("steady_start", &steady_start);     // Z11 over t >= steady_start x duration
        b->Visit("load_time", &load_time);           // [s] over which the weight is hung on
      }, kRequired);
    }
  }
  /// The keys the door study shares: start, controllers, seed, and BilateralConfig's
  /// `controller:` and `link:` blocks.
  template <class Archive>
  void SerializeCommon(Archive* a) {
    a->Visit("start", &start, kRequired);  // both arms [rad], J1..J4
    a->Visit("controllers", &controllers);
    a->Visit("seed", &seed);               // of the scene's random sources
    bilateral.Serialize(a);
  }

  /// Weight `m` [kg].
  double WeightKg(int m) const { return weights[m] * (weight_unit == MassUnit::kPound ? kKilogramsPerPound : 1.0); }
  int magnitudes() const { return kind == ExperimentKind::kFreeMotion ? static_cast<int>(amplitudes.size()) : static_cast<int>(weights.size()); }
  /// Throws FieldError naming the field (Document::Validate adds the file and line).
  void Validate() const;
  /// What SerializeCommon reads: the start pose, the controller names, both sides (each
  /// ArmSideConfig::Validate) and the link.
  void ValidateControllerSettings() const;
};

/// Reads a scenario file. Throws ConfigError naming the file, line and field.
ExperimentConfig LoadExperiment(const std::string& path);

/// One trial's record: a log with one row per 2 ms cycle (MakeTrialLog's channels: true
/// positions and velocities, the estimates as the sides see them, the true torques, the scale),
/// and the run loop's fault bookkeeping.
struct TrialLog {
  Log log;
  int faults = 0;                    ///< cycles in which a side was faulted
  /// The first fault: which side, why, at which joint and cycle, and the last records before it.
  std::string fault_description;
  FirstFault first_fault;            ///< the same first fault, as the run loop recorded it
  void WriteCsv(const std::string& path) const { s4c::WriteCsv(log, path); }
};

/// The channels of a trial log: t, q_l, q_f, dq_l, dq_f (true), tau_h_hat, tau_e_hat (the
/// estimates: minus the leader's, the follower's), tau_h_true, tau_e_true, scale (the kitchen
/// scale's reading, 0.1 g resolution [N]), sat_l, sat_f (1 where the side's supervisor clamped
/// the joint's torque); `dof` joints, room for `rows` cycles.
/// `run` names the run and `duration` is its length [s] (< 0: rows x 2 ms) for the up-front
/// refusal of a log that would not fit (ReserveLog in scenarios/memory.h).
Log MakeTrialLog(int dof, std::size_t rows, const std::string& run = "a trial", double duration = -1);

/// The channels of both sides' passivity observers (controller/teleop/passivity.h), as trial and
/// door logs carry them: ein_l, eout_l, w_l, pcd_l and the same for _f, `joints` wide [J].
void AddPassivityChannels(Log* log, int joints);

/// Writes both sides' observers into the current row of a log with AddPassivityChannels'
/// channels; a controller without an observer leaves its columns unset (NaN). Real-time safe.
class PassivityRecorder {
 public:
  explicit PassivityRecorder(const Log& log);
  void Record(const Bilateral& system, Log* log) const noexcept;

 private:
  std::array<int, 8> at_;
};

/// The channel's energy over a log with AddPassivityChannels' channels, read chunk by chunk:
/// the lowest sum over the joints of E_in_l + E_in_f - E_out_l - E_out_f (at most 0), per side
/// the lowest W (at most 0), the energy dissipated, and the share of rows in which the
/// dissipated energy grew. All NaN for a log without an observer's values.
struct ChannelEnergy {
  double min_energy = std::numeric_limits<double>::quiet_NaN();
  double observed_min[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double dissipated[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double damping_fraction[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};
ChannelEnergy ScoreChannelEnergy(const Log& log);

/// Per-joint metrics of one trial.
struct TrialMetrics {
  std::string controller;
  int magnitude = 0, trial = 0;
  JointVector tracking_nrmse;      ///< free motion [%]
  JointVector leader_impedance;    ///< free motion [N m / rad]
  JointVector force_tracking_nrmse;///< hard contact [%]
  JointVector z11;                 ///< hard contact [N m / rad]
  JointVector estimation_nrmse_leader, estimation_nrmse_follower;  ///< [%] (NaN where the truth is flat)
  double scale_mean_newton = 0;    ///< hard contact, steady window
  /// Hard contact: the scale read at the start (the first cycle at or after analysis_start, once
  /// the flange has landed) and at the end of the trial (its last cycle) [N], as the group read it.
  double scale_start_newton = 0, scale_end_newton = 0;
  /// The paper's group's formulas (their plotting scripts), over the whole log, no window:
  ///  tracking RMSE(q_f - q_l) / (max q_f - min q_f) x 100 [%]; leader impedance
  ///  RMS(ext_L) / RMS(q_l - q_l[0]) [N m/rad]; force tracking RMSE(ext_L + ext_F) / |mean(ext_L)|
  ///  x 100 [%]; Z11 RMS(ext_L) / RMSE(q_f - q_l) [N m/rad]; estimation (Table III) with the
  ///  estimates low-passed by a 5 Hz RC filter, RMSE(tau_true - estimate) / |mean(estimate)| x 100
  ///  [%]. ext_L = -tau_h_hat and ext_F = tau_e_hat are the arms' raw estimates.
  JointVector group_tracking_nrmse, group_leader_impedance, group_force_tracking_nrmse, group_z11;
  JointVector group_estimation_nrmse_leader, group_estimation_nrmse_follower;
  /// Passivity of the teleoperator two-port: the smallest value over the trial of the energy
  /// it has absorbed, E(t) = integral(tau_h . dq_l - tau_e . dq_f) dt with the true torques
  /// [J]. Negative: it gave out more energy than it took in.
  double min_energy = 0;
  /// The channel's passivity observer (controller/teleop/passivity.h), from the sides' logs:
  /// the smallest value over the trial of the energy the channel has absorbed, summed over the
  /// joints, E_in_l + E_in_f - E_out_l - E_out_f [J] (negative: the channel generated energy);
  /// per side [0] leader, [1] follower, the smallest observed W over the trial and the joints
  /// [J]; the energy the passivity controller dissipated [J]; and the share of the trial's
  /// cycles in which it damped any joint. NaN for a controller without an observer.
  double channel_min_energy = std::numeric_limits<double>::quiet_NaN();
  double observed_min[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double dissipated[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double damping_fraction[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double max_position_error = 0;   ///< max |q_l - q_f| over the trial [rad]
  int faults = 0;
  std::string fault_description;   ///< the first fault, with the last records before it
  /// Torque saturation per joint over the whole trial: [0] the leader, [1] the follower.
  SaturationTime saturation[2];
  /// Stable: no fault and the arms stayed together (max |q_l - q_f| < 0.5 rad).
  bool stable() const { return faults == 0 && max_position_error < 0.5; }
};

/// The scene seed of trial `trial` at magnitude `magnitude` (every random source of the plant).
std::uint64_t TrialSeed(const ExperimentConfig& config, int magnitude, int trial) noexcept;
/// Free motion: the operator's torque on the leader at time `t` of the trial [N m],
/// A_j sin(2 pi f_j t + phase_j), phase_j = trial phase_per_trial + j phase_per_joint. The
/// lockstep trial and a per-arm program's simulated operator apply the same. Real-time safe
/// (`tau` must have the joints' size).
void OperatorTorque(const ExperimentConfig& config, int magnitude, int trial, double t, JointVector* tau) noexcept;
/// Hard contact: the fraction of weight `magnitude` hung on the leader at time `t`, 0..1 (it is
/// hung on over load_time, so the leader's truth has a range). Real-time safe.
double WeightLoaded(const ExperimentConfig& config, double t) noexcept;
/// Hard contact: the weight of magnitude `magnitude` as the payload "weight" of `leader`.
void AddTrialWeight(const ExperimentConfig& config, int magnitude, sim::ArmSetup* leader);

/// Runs one trial of `controller`. Real-time rules hold inside the loop; the log is preallocated.
/// With `end_png`, renders the last state from the experiment's camera to that file. With
/// `observer`, calls it after every cycle (with the operator's torque or the weight hung on) and
/// ends the trial early when it returns false.
TrialLog RunTrial(const ExperimentConfig& config, const std::string& controller, int magnitude, int trial,
                  const std::string& end_png = "", CycleObserver* observer = nullptr);

/// Metrics of a trial log, by the primitives of scoring.h.
TrialMetrics Score(const ExperimentConfig& config, const TrialLog& log);

/// Passive: the two-port never gave out more than kPassivityTolerance of energy
/// (min_energy > -kPassivityTolerance) and no supervisor fault stopped it. A fault is not
/// evidence of passivity: once a side faults the other holds (the fault crosses the link), so
/// the energy a runaway was about to give out is never measured.
bool Passive(const TrialMetrics& m);

}  // namespace s4c::scenarios
