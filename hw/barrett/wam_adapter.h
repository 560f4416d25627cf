#pragma once
// WamAdapter<DOF>: the libbarrett System through which libbarrett's execution manager runs s4c's
// loop on a WAM (DOF 4: the leader; DOF 7: the follower with its wrist held). C++14 only: it
// includes libbarrett (see wam_cycle.h for why the backend is split).
//
// Wiring on a real arm (WamSession does it):
//   wam.jpOutput -> jpInput, wam.jvOutput -> jvInput, wam.gravity.output -> gravityInput,
//   output -> wam.input, with libbarrett's gravity compensation off (wam.gravityCompensate(false)):
//   s4c's controller commands the full joint torque of the joints it controls.
//
// Each cycle (operate):
//   - latch q, dq (libbarrett's filtered velocity) and libbarrett's gravity torque into the
//     WamCycle; a NaN or infinite value makes the adapter hold (kWamHoldNonFiniteInput);
//   - measure the time since the previous cycle; beyond max_cycle_gap the cycle is flagged
//     missed (s4c's ExternalClock faults on it and the arm holds);
//   - call the callback (s4c's RunLoop cycle), which writes the torque of joints [0, controlled);
//   - output, per joint, saturated at torque_limit:
//       commanding: tau_s4c for j < controlled (a non-finite one makes it hold instead);
//                   g_j + kp_j (q0_j - q_j) - kd_j dq_j for j >= controlled (q0: the position
//                   at the first cycle: the wrist held where it started);
//       holding:    g_j + kp_j (q_h_j - q_j) - kd_j dq_j for every joint (q_h: the position when
//                   the hold began): libbarrett's gravity compensation plus a position hold.
//     A term that is not finite (a NaN input) is left out of the hold, so the output is always
//     finite: with every input NaN the adapter outputs zero torque.
// Real-time safe: operate() allocates nothing, takes no lock, starts no thread, throws nothing.

#include <s4c/hw/barrett/wam_cycle.h>

#include <barrett/systems/abstract/execution_manager.h>
#include <barrett/systems/abstract/single_io.h>
#include <barrett/systems/abstract/system.h>
#include <barrett/units.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace s4c {
namespace hw {

/// The monotonic clock (std::chrono::steady_clock: clock_gettime, no system call on Linux).
class SteadyTimeSource final : public WamTimeSource {
 public:
  double Seconds() noexcept override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
};

template <std::size_t DOF>
class WamAdapter : public barrett::systems::System,
                   public barrett::systems::SingleOutput<typename barrett::units::JointTorques<DOF>::type> {
  BARRETT_UNITS_TEMPLATE_TYPEDEFS(DOF);

 public:
  Input<jp_type> jpInput;       ///< joint positions [rad] (wam.jpOutput)
  Input<jv_type> jvInput;       ///< filtered joint velocities [rad/s] (wam.jvOutput)
  Input<jt_type> gravityInput;  ///< gravity torque at q [N m] (wam.gravity.output)

  /// `io` and `callback` must outlive the adapter; `time` may be null (the monotonic clock).
  /// Throws std::invalid_argument on a config that does not fit DOF.
  WamAdapter(const WamAdapterConfig& config, WamCycle* io, WamCycleCallback* callback,
             WamTimeSource* time = nullptr, const std::string& sys_name = "s4c")
      : System(sys_name), barrett::systems::SingleOutput<jt_type>(this),
        jpInput(this), jvInput(this), gravityInput(this),
        config_(config), io_(*io), callback_(*callback), time_(time ? time : &steady_) {
    if (config.dof != static_cast<int>(DOF))
      throw std::invalid_argument("WamAdapter: config.dof is " + std::to_string(config.dof) + ", the arm has " +
                                  std::to_string(DOF) + " joints");
    if (config.controlled < 1 || config.controlled > config.dof)
      throw std::invalid_argument("WamAdapter: config.controlled must be in [1, " + std::to_string(DOF) + "], found " +
                                  std::to_string(config.controlled));
    for (std::size_t j = 0; j < DOF; ++j)
      if (!(config.hold_kp[j] >= 0) || !(config.hold_kd[j] >= 0) || !(config.torque_limit[j] > 0) ||
          !std::isfinite(config.hold_kp[j] + config.hold_kd[j] + config.torque_limit[j]))
        throw std::invalid_argument("WamAdapter: joint " + std::to_string(j + 1) +
                                    ": hold_kp, hold_kd must be finite and >= 0, torque_limit finite and > 0");
    if (!(config.max_cycle_gap > 0))
      throw std::invalid_argument("WamAdapter: max_cycle_gap must be > 0 s");
    io_.dof = config.dof;
    io_.controlled = config.controlled;
    tau_.setZero();
  }
  ~WamAdapter() override { mandatoryCleanUp(); }

  /// The hold's target [rad] (valid while holding); the wrist's target is its start position.
  double hold_position(int j) const noexcept { return q_hold_[j]; }

 protected:
  void operate() override {
    const jp_type& q = jpInput.getValue();
    const jv_type& dq = jvInput.getValue();
    const jt_type& g = gravityInput.getValue();
    const double period = getExecutionManager() ? getExecutionManager()->getPeriod() : 0.0;
    const double now = time_->Seconds();

    bool finite = true;
    for (std::size_t j = 0; j < DOF; ++j) {
      io_.q[j] = q[j];
      io_.dq[j] = dq[j];
      io_.gravity[j] = g[j];
      finite = finite && std::isfinite(q[j]) && std::isfinite(dq[j]) && std::isfinite(g[j]);
      if (std::isfinite(q[j])) q_last_[j] = q[j];
    }
    if (!finite) io_.Hold(kWamHoldNonFiniteInput);
    if (first_) {
      for (std::size_t j = 0; j < DOF; ++j) q_start_[j] = q_last_[j];
      io_.gap = 0.0;
      io_.cycle = 0;
    } else {
      io_.gap = now - last_seconds_;
      ++io_.cycle;
    }
    last_seconds_ = now;
    io_.missed = !first_ && !(io_.gap <= config_.max_cycle_gap);
    io_.period = period;
    io_.t = static_cast<double>(io_.cycle) * period;
    io_.holding = holding_;
    for (std::size_t j = 0; j < DOF; ++j) io_.tau_sent[j] = tau_[j];
    first_ = false;

    callback_.RunCycle();

    bool hold = io_.hold_requested();
    if (!hold)
      for (int j = 0; j < config_.controlled; ++j)
        if (!std::isfinite(io_.tau[j])) {
          io_.Hold(kWamHoldNonFiniteTorque);
          hold = true;
          break;
        }
    if (hold && !holding_)
      for (std::size_t j = 0; j < DOF; ++j) q_hold_[j] = q_last_[j];
    holding_ = hold;
    for (std::size_t j = 0; j < DOF; ++j) {
      double u;
      if (!hold && static_cast<int>(j) < config_.controlled)
        u = io_.tau[j];
      else
        u = HoldTorque(j, hold ? q_hold_[j] : q_start_[j], q[j], dq[j], g[j]);
      const double lim = config_.torque_limit[j];
      tau_[j] = std::min(lim, std::max(-lim, u));
    }
    this->outputValue->setData(&tau_);
  }

 private:
  double HoldTorque(std::size_t j, double target, double q, double dq, double g) const noexcept {
    double u = 0.0;
    if (std::isfinite(g)) u += g;
    if (std::isfinite(q)) u += config_.hold_kp[j] * (target - q);
    if (std::isfinite(dq)) u -= config_.hold_kd[j] * dq;
    return u;
  }

  WamAdapterConfig config_;
  WamCycle& io_;
  WamCycleCallback& callback_;
  SteadyTimeSource steady_;
  WamTimeSource* time_;
  jt_type tau_;
  double q_last_[kWamMaxDof] = {};
  double q_start_[kWamMaxDof] = {};
  double q_hold_[kWamMaxDof] = {};
  double last_seconds_ = 0.0;
  bool first_ = true;
  bool holding_ = false;

  DISALLOW_COPY_AND_ASSIGN(WamAdapter);
};

}  // namespace hw
}  // namespace s4c
