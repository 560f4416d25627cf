#include <s4c/controller/run/run_loop.h>

#include <algorithm>
#include <cstdio>

namespace s4c {

RunLoop::RunLoop(std::vector<LoopArm> arms, Clock& clock, Link* link)
    : arms_(std::move(arms)), clock_(clock), link_(link) {
  if (arms_.empty() || arms_.size() > 2)
    throw ConfigError("run loop: expected one or two arms, found " + std::to_string(arms_.size()));
  if (link_ && arms_.size() == 1 && arms_[0].side < 0)
    throw ConfigError("run loop: arm '" + arms_[0].name + "' is alone on a link: it must name its side (0 or 1)");
  for (const LoopArm& a : arms_) {
    if (!a.backend || !a.controller) throw ConfigError("run loop: arm '" + a.name + "' has no backend or no controller");
    if (a.backend->dof() != a.controller->dof())
      throw ConfigError("run loop: arm '" + a.name + "': the backend has " + std::to_string(a.backend->dof()) +
                        " joints, its controller " + std::to_string(a.controller->dof()));
  }
  slots_.resize(arms_.size());
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    const int side = arms_[i].side < 0 ? static_cast<int>(i) : arms_[i].side;
    if (side > 1) throw ConfigError("run loop: arm '" + arms_[i].name + "': side " + std::to_string(side) + ", expected 0 or 1");
    slots_[i].side = side;
  }
  if (arms_.size() == 2 && slots_[0].side == slots_[1].side)
    throw ConfigError("run loop: arms '" + arms_[0].name + "' and '" + arms_[1].name + "' are on the same side of the link");
  Reset();
}

void RunLoop::Reset() noexcept {
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    Slot& s = slots_[i];
    s.state = ArmState::Zero(arms_[i].backend->dof());
    arms_[i].backend->Resume();
    arms_[i].backend->Read(&s.state);
    arms_[i].controller->Reset(s.state);
    s.tau.setZero(arms_[i].backend->dof());
    s.status = Status::kOk;
    s.got = false;
  }
  cycle_ = faulted_cycles_ = 0;
  clock_status_ = Status::kOk;
  first_ = FirstFault{};
}

Status RunLoop::Cycle(LoopHooks* hooks) noexcept {
  if (hooks) hooks->BeforeCycle(*this);
  Status worst = Status::kOk;
  const int n = arm_count();
  for (int i = 0; i < n; ++i) {
    Slot& s = slots_[i];
    ArmBackend& backend = *arms_[i].backend;
    backend.Read(&s.state);
    s.got = link_ && link_->Receive(s.side, cycle_, &s.in);
    s.status = arms_[i].controller->Update(s.state, s.got ? &s.in : nullptr, &s.tau, &s.out);
    if (s.status == Status::kFault) {
      backend.Hold();
    } else {
      // A torque the backend refuses (wrong size, not finite) has made it hold: a fault.
      const Status w = backend.Write(s.tau);
      if (w == Status::kBadSize || w == Status::kNotFinite) s.status = Status::kFault;
    }
    worst = Worse(worst, s.status);
  }
  if (link_)
    for (int i = 0; i < n; ++i) link_->Send(slots_[i].side, slots_[i].out, cycle_);
  if (hooks) hooks->AfterUpdate(*this);
  clock_status_ = clock_.Tick();
  worst = Worse(worst, clock_status_);
  Bookkeep(worst);
  ++cycle_;
  if (hooks) hooks->AfterCycle(*this);
  return worst;
}

void RunLoop::Bookkeep(Status worst) noexcept {
  const int n = arm_count();
  const std::size_t at = cycle_ % FirstFault::kHistory;
  ring_t_[at] = slots_[0].state.t;
  for (int i = 0; i < n; ++i) ring_q_[at][i] = slots_[i].state.q;
  if (worst != Status::kFault) return;
  ++faulted_cycles_;
  if (first_.happened) return;
  first_.happened = true;
  first_.cycle = cycle_;
  first_.clock_status = clock_status_;
  for (int i = 0; i < n && first_.arm < 0; ++i)
    if (slots_[i].status == Status::kFault) {
      first_.arm = i;
      first_.fault = arms_[i].controller->fault();
      first_.joint = arms_[i].controller->fault_joint();
    }
  first_.t = slots_[std::max(first_.arm, 0)].state.t;
  const std::uint64_t count = std::min<std::uint64_t>(cycle_ + 1, FirstFault::kHistory);
  first_.history = static_cast<int>(count);
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::size_t from = (cycle_ + 1 - count + k) % FirstFault::kHistory;
    first_.t_history[k] = ring_t_[from];
    for (int i = 0; i < n; ++i) first_.q_history[k][i] = ring_q_[from][i];
  }
}

Status RunLoop::Run(std::uint64_t cycles, LoopHooks* hooks, const std::function<void(std::uint64_t)>& progress,
                    std::uint64_t progress_every) {
  Status worst = Status::kOk;
  for (std::uint64_t c = 0; c < cycles; ++c) {
    worst = Worse(worst, Cycle(hooks));
    if (progress && progress_every > 0 && (c + 1) % progress_every == 0) progress(c + 1);
  }
  return worst;
}

std::string RunLoop::DescribeFirstFault() const {
  if (!first_.happened) return "";
  char b[160];
  std::string d;
  if (first_.arm < 0) {
    std::snprintf(b, sizeof(b), "clock: %s, t = %.3f s (cycle %llu)", ToString(first_.clock_status), first_.t,
                  static_cast<unsigned long long>(first_.cycle));
    d = b;
  } else {
    d = arms_[first_.arm].name + ": " + ToString(first_.fault);
    if (first_.joint >= 0) d += " at joint " + std::to_string(first_.joint + 1);
    std::snprintf(b, sizeof(b), ", t = %.3f s (cycle %llu)", first_.t, static_cast<unsigned long long>(first_.cycle));
    d += b;
  }
  // The clock knows what a time base's fault was (an input the sim refused, an instability).
  const std::string clock = clock_.DescribeFault();
  if (!clock.empty()) d += "; " + clock;
  const bool pair = arm_count() == 2;
  d += pair ? "; last records (t, q_" + arms_[0].name + " - q_" + arms_[1].name + " per joint):"
            : "; last records (t, q_" + arms_[0].name + " per joint):";
  for (int k = 0; k < first_.history; ++k) {
    std::snprintf(b, sizeof(b), " [%.3f", first_.t_history[k]);
    d += b;
    const JointVector& a = first_.q_history[k][0];
    for (int j = 0; j < a.size(); ++j) {
      const double v = pair && first_.q_history[k][1].size() == a.size() ? a(j) - first_.q_history[k][1](j) : a(j);
      std::snprintf(b, sizeof(b), " %.4g", v);
      d += b;
    }
    d += "]";
  }
  return d;
}

}  // namespace s4c

#include <s4c/controller/run/log.h>

namespace s4c {

ArmChannels ArmChannels::Add(Log* log, const std::string& p, int dof) {
  ArmChannels c;
  c.t = log->AddScalar(p + "t", "s", "time of the measurement");
  c.q = log->AddJoints(p + "q", "rad", dof, "measured joint positions (encoder resolution)");
  c.dq = log->AddJoints(p + "dq", "rad/s", dof, "velocity as the arm reports it (backward difference, low-pass)");
  c.tau_cmd = log->AddJoints(p + "tau_cmd", "N m", dof, "torque commanded the cycle before, as the drives took it");
  c.tau = log->AddJoints(p + "tau", "N m", dof, "the controller's torque this cycle");
  std::string codes;
  for (int k = 0; k <= static_cast<int>(Status::kFault); ++k)
    codes += (k ? ", " : "") + std::to_string(k) + " " + ToString(static_cast<Status>(k));
  c.status = log->AddScalar(p + "status", "1", "the controller's Status: " + codes);
  return c;
}

void ArmChannels::Record(Log* log, const RunLoop& loop, int i) const noexcept {
  const ArmState& s = loop.state(i);
  log->Set(t, s.t);
  log->Set(q, s.q);
  log->Set(dq, s.dq);
  log->Set(tau_cmd, s.tau_cmd);
  log->Set(tau, loop.torque(i));
  log->Set(status, static_cast<double>(loop.status(i)));
}

}  // namespace s4c
