#include <s4c/controller/teleop/joint_pid.h>

#include <cmath>
#include <limits>
#include <string>

namespace s4c {

PidGains PidGains::PaperTableII() {
  PidGains g;
  g.kp.resize(4);
  g.ki.resize(4);
  g.kd.resize(4);
  g.output_limit.resize(4);
  g.kp << 750, 1000, 400, 200;
  g.ki << 2.5, 1, 2.5, 0.5;
  g.kd << 8.3, 8, 3.3, 0.8;
  g.output_limit << 50, 80, 50, 30;
  g.integrator_limit = g.output_limit;
  return g;
}

void PidGains::Validate(int dof) const {
  auto check = [dof](const JointVector& v, const char* name) {
    const std::string field = std::string("pid: ") + name;
    if (v.size() != dof)
      throw FieldError(&v, field, "expected " + std::to_string(dof) + " values, found " + std::to_string(v.size()));
    for (int i = 0; i < v.size(); ++i) {
      if (std::isnan(v(i)) || v(i) < 0)
        throw FieldError(&v, field,
                         "expected a value >= 0 at J" + std::to_string(i + 1) + ", found " + FormatNumber(v(i)), i);
    }
  };
  check(kp, "kp");
  check(ki, "ki");
  check(kd, "kd");
  check(integrator_limit, "integrator_limit");
  check(output_limit, "output_limit");
}

JointPid::JointPid(const PidGains& gains, double T) : gains_(gains), T_(T) {
  gains_.Validate(static_cast<int>(gains.kp.size()));
  if (!(T > 0) || !std::isfinite(T))
    throw ConfigError("pid: expected a period > 0, found " + std::to_string(T));
  Reset();
}

void JointPid::Reset() noexcept {
  e_prev_.setZero(dof());
  integral_.setZero(dof());
  primed_ = false;
}

Status JointPid::Step(const JointVector& ref, const JointVector& fb, JointVector* u) noexcept {
  const int n = dof();
  u->setZero(n);
  if (ref.size() != n || fb.size() != n) return Status::kBadSize;
  if (!ref.allFinite() || !fb.allFinite()) return Status::kNotFinite;
  const JointVector e = ref - fb;
  const bool first = !primed_;
  if (first) {
    e_prev_ = e;
    primed_ = true;
  }
  Status status = Status::kOk;
  for (int i = 0; i < n; ++i) {
    const double I_lim = gains_.integrator_limit(i);
    if (!first)
      integral_(i) = std::fmax(-I_lim, std::fmin(I_lim, integral_(i) + gains_.ki(i) * T_ * e_prev_(i)));
    const double v = gains_.kp(i) * e(i) + integral_(i) + gains_.kd(i) * (e(i) - e_prev_(i)) / T_;
    const double lim = gains_.output_limit(i);
    if (std::fabs(v) > lim) status = Status::kLimit;
    (*u)(i) = std::fmax(-lim, std::fmin(lim, v));
  }
  e_prev_ = e;
  return status;
}

}  // namespace s4c
