#include <s4c/controller/ident/fourier_trajectory.h>

#include <cmath>
#include <utility>
#include <string>

namespace s4c {

void FourierTrajectory::Evaluate(double t, JointVector* q, JointVector* dq, JointVector* ddq) const noexcept {
  const int n = dof(), N = harmonics();
  *q = q0;
  dq->setZero(n);
  ddq->setZero(n);
  for (int l = 1; l <= N; ++l) {
    const double wl = w_f * l, s = std::sin(wl * t), c = std::cos(wl * t);
    for (int i = 0; i < n; ++i) {
      const double ai = a(i, l - 1), bi = b(i, l - 1);
      (*q)(i) += (ai * s - bi * c) / wl;
      (*dq)(i) += ai * c + bi * s;
      (*ddq)(i) += wl * (-ai * s + bi * c);
    }
  }
}

FourierTrajectory FourierTrajectory::FromFree(const Eigen::VectorXd& x, int dof, int harmonics, double w_f) {
  FourierTrajectory t;
  t.w_f = w_f;
  t.q0.resize(dof);
  t.a = Eigen::MatrixXd::Zero(dof, harmonics);
  t.b = Eigen::MatrixXd::Zero(dof, harmonics);
  const int per = 1 + 2 * (harmonics - 1);
  for (int i = 0; i < dof; ++i) {
    t.q0(i) = x(i * per);
    for (int l = 2; l <= harmonics; ++l) {
      t.a(i, l - 1) = x(i * per + l - 1);
      t.b(i, l - 1) = x(i * per + harmonics - 1 + l - 1);
      t.a(i, 0) -= t.a(i, l - 1);
      t.b(i, 0) -= l * t.b(i, l - 1);
    }
  }
  return t;
}

void FourierTrajectory::Validate() const {
  if (!(w_f > 0) || !std::isfinite(w_f)) throw ConfigError("trajectory: w_f must be > 0 rad/s");
  if (a.rows() != dof() || b.rows() != dof() || a.cols() != b.cols() || a.cols() < 1)
    throw ConfigError("trajectory: coefficient matrices must be dof x harmonics, found a " +
                      std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + ", b " +
                      std::to_string(b.rows()) + "x" + std::to_string(b.cols()) + " for " +
                      std::to_string(dof()) + " joints");
  if (!q0.allFinite() || !a.allFinite() || !b.allFinite()) throw ConfigError("trajectory: coefficients not finite");
}

void ExcitationLimits::Validate(int dof) const {
  for (auto [v, name] : {std::pair{&lower, "lower"}, std::pair{&upper, "upper"}, std::pair{&velocity, "velocity"},
                         std::pair{&acceleration, "acceleration"}})
    if (v->size() != dof)
      throw FieldError(v, std::string("excitation limits: ") + name,
                       "expected " + std::to_string(dof) + " values, found " + std::to_string(v->size()));
  for (int i = 0; i < dof; ++i) {
    if (!(lower(i) < upper(i)))
      throw FieldError(&lower, "excitation limits: lower",
                       "joint " + std::to_string(i + 1) + ": lower " + FormatNumber(lower(i)) +
                           " must be below upper " + FormatNumber(upper(i)),
                       i);
    if (!(velocity(i) > 0))
      throw FieldError(&velocity, "excitation limits: velocity",
                       "joint " + std::to_string(i + 1) + ": expected > 0, found " + FormatNumber(velocity(i)), i);
    if (!(acceleration(i) > 0))
      throw FieldError(&acceleration, "excitation limits: acceleration",
                       "joint " + std::to_string(i + 1) + ": expected > 0, found " + FormatNumber(acceleration(i)), i);
  }
}

}  // namespace s4c
