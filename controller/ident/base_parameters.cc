#include <s4c/controller/ident/base_parameters.h>

#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <random>

namespace s4c {

Eigen::VectorXd BaseParameters::EquivalentStandard(const Eigen::VectorXd& pi_b) const {
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(standard_count);
  for (int j = 0; j < count(); ++j) pi(independent[j]) = pi_b(j);
  return pi;
}

Eigen::MatrixXd BaseParameters::Select(const RegressorMatrix& Y) const {
  Eigen::MatrixXd Yb(Y.rows(), count());
  for (int j = 0; j < count(); ++j) Yb.col(j) = Y.col(independent[j]);
  return Yb;
}

BaseParameters ComputeBaseParameters(Regressor& regressor, int samples, unsigned seed,
                                     double tolerance) {
  const int n = regressor.dof(), c = regressor.cols();
  RegressorMatrix W(samples * n, c);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uq(-M_PI, M_PI), udq(-2, 2), uddq(-5, 5);
  JointVector q(n), dq(n), ddq(n);
  for (int s = 0; s < samples; ++s) {
    for (int i = 0; i < n; ++i) {
      q(i) = uq(rng);
      dq(i) = udq(rng);
      ddq(i) = uddq(rng);
    }
    if (regressor.Compute(q, dq, ddq, &W, s * n) != Status::kOk)
      throw ModelError("base parameters: the regressor of '" + regressor.model().name() +
                       "' is not finite at a random state");
  }
  // Columns with no effect on any torque.
  const double scale = W.cwiseAbs().maxCoeff();
  std::vector<int> live;
  for (int j = 0; j < c; ++j)
    if (W.col(j).cwiseAbs().maxCoeff() > tolerance * scale) live.push_back(j);
  Eigen::MatrixXd Wl(W.rows(), live.size());
  for (size_t j = 0; j < live.size(); ++j) Wl.col(j) = W.col(live[j]);

  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Wl);
  qr.setThreshold(tolerance);
  qr.compute(Wl);
  const int r = static_cast<int>(qr.rank());
  const auto& perm = qr.colsPermutation().indices();
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(r, Wl.cols()).triangularView<Eigen::Upper>();

  BaseParameters b;
  b.standard_count = c;
  for (int j = 0; j < r; ++j) b.independent.push_back(live[perm(j)]);
  for (int j = r; j < static_cast<int>(live.size()); ++j) b.dependent.push_back(live[perm(j)]);
  const Eigen::MatrixXd R1 = R.leftCols(r), R2 = R.rightCols(Wl.cols() - r);
  b.K_d = R1.triangularView<Eigen::Upper>().solve(R2);
  // Regrouping coefficients are sums of products of lengths: round off solver noise.
  for (int i = 0; i < b.K_d.rows(); ++i)
    for (int j = 0; j < b.K_d.cols(); ++j)
      if (std::fabs(b.K_d(i, j)) < 1e-10) b.K_d(i, j) = 0.0;
  b.K = Eigen::MatrixXd::Zero(r, c);
  for (int i = 0; i < r; ++i) {
    b.K(i, b.independent[i]) = 1.0;
    for (size_t j = 0; j < b.dependent.size(); ++j) b.K(i, b.dependent[j]) = b.K_d(i, j);
  }
  const auto& names = regressor.names();
  for (int i = 0; i < r; ++i) {
    std::string s = names[b.independent[i]];
    for (size_t j = 0; j < b.dependent.size(); ++j) {
      const double k = b.K_d(i, j);
      if (k == 0.0) continue;
      char buf[64];
      if (std::fabs(std::fabs(k) - 1.0) < 1e-12)
        std::snprintf(buf, sizeof(buf), " %c %s", k < 0 ? '-' : '+', names[b.dependent[j]].c_str());
      else
        std::snprintf(buf, sizeof(buf), " %c %.6g %s", k < 0 ? '-' : '+', std::fabs(k), names[b.dependent[j]].c_str());
      s += buf;
    }
    b.names.push_back(s);
  }
  return b;
}

}  // namespace s4c
