#include <s4c/hw/barrett/wam_backend.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace s4c::hw {

WamBackend::WamBackend(WamCycle* io) : io_(*io), dof_(io->controlled) {
  if (io->dof < 1 || io->dof > kWamMaxDof || io->controlled < 1 || io->controlled > io->dof)
    throw ConfigError("WamBackend: the WamCycle has dof " + std::to_string(io->dof) + " and controlled " +
                      std::to_string(io->controlled) + "; construct the WamAdapter on it first");
}

Status WamBackend::Read(ArmState* state) noexcept {
  state->q.resize(dof_);
  state->dq.resize(dof_);
  state->tau_cmd.resize(dof_);
  for (int j = 0; j < dof_; ++j) {
    state->q(j) = io_.q[j];
    state->dq(j) = io_.dq[j];
    state->tau_cmd(j) = io_.tau_sent[j];
  }
  state->t = io_.t;
  state->cycle = io_.cycle;
  // A hold the controller did not ask for (non-finite input, missed cycle, safety event) must
  // reach it as an arm fault, so that its supervisor latches and it stops commanding.
  state->status = io_.hold_requested() ? Status::kFault : Status::kOk;
  return state->status;
}

Status WamBackend::Write(const JointVector& tau) noexcept {
  if (tau.size() != dof_) {
    io_.Hold(kWamHoldNonFiniteTorque);
    return Status::kBadSize;
  }
  if (!tau.allFinite()) {
    io_.Hold(kWamHoldNonFiniteTorque);
    return Status::kNotFinite;
  }
  for (int j = 0; j < dof_; ++j) io_.tau[j] = tau(j);
  return Status::kOk;
}

Status ExternalClock::Tick() noexcept {
  if (!io_.missed) return Status::kOk;
  io_.Hold(kWamHoldMissedCycle);
  return Status::kFault;
}

SafetyBoardLimits SafetyBoardLimitsFor(const SupervisorConfig& limits, int dof, double margin, double velocity_cap) {
  if (dof != 4 && dof != 7) throw ConfigError("SafetyBoardLimitsFor: a WAM has 4 or 7 joints, not " + std::to_string(dof));
  const int n = static_cast<int>(limits.torque_limit.size());
  if (n < 4 || n > dof || limits.velocity_limit.size() != n)
    throw ConfigError("SafetyBoardLimitsFor: expected torque_limit and velocity_limit of 4.." + std::to_string(dof) +
                      " joints, found " + std::to_string(n) + " and " + std::to_string(limits.velocity_limit.size()));
  if (!(margin >= 1.0) || !(velocity_cap > 0.0))
    throw ConfigError("SafetyBoardLimitsFor: margin must be >= 1 and velocity_cap > 0");
  const auto L = [&](int j) { return std::abs(limits.torque_limit(j)); };
  double motor = std::max({L(0) / 42.0, L(1) / (2 * 28.25) + L(2) / (2 * 16.8155), L(3) / 18.0});
  // Wrist (J5/J6 differential at 9.7, J7 at 14.93) only where s4c commands those joints.
  if (n >= 6) motor = std::max(motor, L(4) / (2 * 9.7) + L(5) / (2 * 9.7));
  if (n >= 7) motor = std::max(motor, L(6) / 14.93);
  // Distance of the watched point (0.35 m beyond the elbow) from each axis, by the triangle
  // inequality over the DH offsets: J1, J2 through the shoulder: 0.55 + 0.045 + 0.045 + 0.35;
  // J3 (upper-arm twist): 0.045 + 0.045 + 0.35; J4 (elbow): 0.045 + 0.35; J5 along the forearm
  // through the point: 0; J6, J7 at the wrist centre 0.30 m from the elbow: 0.05.
  const double r[kWamMaxDof] = {0.99, 0.99, 0.44, 0.395, 0.0, 0.05, 0.05};
  double v = 0.0;
  for (int j = 0; j < n; ++j) v += std::abs(limits.velocity_limit(j)) * r[j];
  SafetyBoardLimits out;
  out.torque_fault = margin * motor;
  out.velocity_fault = std::min(velocity_cap, margin * v);
  return out;
}

}  // namespace s4c::hw
