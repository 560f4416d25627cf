#include <s4c/controller/ident/estimation.h>

#include <s4c/controller/model/pseudo_inertia.h>

#include <nlopt.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <chrono>
#include <cmath>
#include <sstream>

namespace s4c {

OlsResult SolveOls(const Eigen::MatrixXd& W_b, const Eigen::VectorXd& tau) {
  if (W_b.rows() != tau.size())
    throw ConfigError("OLS: regressor has " + std::to_string(W_b.rows()) + " rows, torque has " +
                      std::to_string(tau.size()));
  if (W_b.rows() < W_b.cols())
    throw ConfigError("OLS: " + std::to_string(W_b.rows()) + " equations for " + std::to_string(W_b.cols()) +
                      " parameters; the log is too short");
  if (!W_b.allFinite() || !tau.allFinite()) throw ConfigError("OLS: the data hold a NaN or infinity");
  // Column scaling only for the rank test, so that units do not decide it.
  const Eigen::VectorXd norms = W_b.colwise().norm();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(W_b);
  OlsResult r;
  r.rows = static_cast<int>(W_b.rows());
  r.R = qr.matrixQR().topRows(W_b.cols()).triangularView<Eigen::Upper>();
  Eigen::MatrixXd Rs = r.R;
  for (int j = 0; j < Rs.cols(); ++j) Rs.col(j) /= norms(j) > 0 ? norms(j) : 1.0;
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Rs).singularValues();
  const double cond = sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1) : std::numeric_limits<double>::infinity();
  r.condition = cond;
  if (!(cond < 1e8)) {
    std::ostringstream s;
    s << "OLS: the regressor is rank deficient (condition number " << cond
      << " after column scaling): the trajectory does not excite every base parameter; use an "
         "optimized excitation";
    throw ConfigError(s.str());
  }
  r.pi_b = qr.solve(tau);
  const Eigen::VectorXd e = W_b * r.pi_b - tau;
  r.residual_rms = std::sqrt(e.squaredNorm() / e.size());
  const double sigma2 = e.squaredNorm() / std::max<Eigen::Index>(1, W_b.rows() - W_b.cols());
  // (R^T R)^-1 diagonal: rows of R^-1 squared.
  const Eigen::MatrixXd Rinv = r.R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(r.R.rows(), r.R.cols()));
  r.std_dev = (Rinv.rowwise().squaredNorm() * sigma2).cwiseSqrt();
  return r;
}

namespace {

// Layout of theta: per joint 10 log-Cholesky entries, then one per drive term (friction and
// armature by log, offset as is).
struct Feasible {
  const Regressor& regressor;
  const BaseParameters& base;
  const OlsResult& ols;
  Eigen::VectorXd prior, prior_scale;
  double prior_weight;
  int evaluations = 0;

  int per() const { return regressor.options().per_joint(); }
  bool IsLogDrive(int k) const {  // k = index within the drive terms of a joint
    const RegressorOptions& o = regressor.options();
    int i = 0;
    if (k == i++) return true;           // F_v
    if (o.coulomb && k == i++) return true;
    if (o.offset && k == i++) return false;
    return true;                         // I_a
  }

  Eigen::VectorXd ToPi(const Eigen::VectorXd& theta) const {
    const int n = regressor.dof(), p = per();
    Eigen::VectorXd pi(n * p);
    for (int j = 0; j < n; ++j) {
      const double* t = theta.data() + j * p;
      Eigen::Matrix4d U = Eigen::Matrix4d::Zero();
      U << std::exp(t[0]), t[1], t[2], t[3], 0, std::exp(t[4]), t[5], t[6], 0, 0, std::exp(t[7]), t[8], 0, 0, 0,
          std::exp(t[9]);
      const Eigen::Matrix4d J = U * U.transpose();
      const Eigen::Matrix3d S = J.topLeftCorner<3, 3>();
      const Eigen::Matrix3d L = S.trace() * Eigen::Matrix3d::Identity() - S;
      pi.segment<10>(j * p) << L(0, 0), L(0, 1), L(0, 2), L(1, 1), L(1, 2), L(2, 2), J(0, 3), J(1, 3), J(2, 3), J(3, 3);
      for (int k = 10; k < p; ++k) pi(j * p + k) = IsLogDrive(k - 10) ? std::exp(t[k]) : t[k];
    }
    return pi;
  }

  Eigen::VectorXd ToTheta(const Eigen::VectorXd& pi) const {
    const int n = regressor.dof(), p = per();
    Eigen::VectorXd theta(n * p);
    for (int j = 0; j < n; ++j) {
      const Eigen::Matrix4d J = PseudoInertia(pi.segment<10>(j * p));
      // J = U U^T with U upper: Cholesky of the reversed matrix.
      const Eigen::Matrix4d P = Eigen::Matrix4d::Identity().rowwise().reverse();
      const Eigen::LLT<Eigen::Matrix4d> llt(P * J * P);
      if (llt.info() != Eigen::Success) throw ModelError("feasible estimate: the prior is not physically consistent");
      const Eigen::Matrix4d U = P * Eigen::Matrix4d(llt.matrixL()) * P;
      double* t = theta.data() + j * p;
      t[0] = std::log(U(0, 0));
      t[1] = U(0, 1);
      t[2] = U(0, 2);
      t[3] = U(0, 3);
      t[4] = std::log(U(1, 1));
      t[5] = U(1, 2);
      t[6] = U(1, 3);
      t[7] = std::log(U(2, 2));
      t[8] = U(2, 3);
      t[9] = std::log(U(3, 3));
      for (int k = 10; k < p; ++k) t[k] = IsLogDrive(k - 10) ? std::log(std::max(pi(j * p + k), 1e-6)) : pi(j * p + k);
    }
    return theta;
  }

  double Cost(const Eigen::VectorXd& theta) const {
    const Eigen::VectorXd pi = ToPi(theta);
    const Eigen::VectorXd d = ols.R * (base.Project(pi) - ols.pi_b);
    const Eigen::VectorXd g = (pi - prior).cwiseQuotient(prior_scale);
    return d.squaredNorm() / ols.rows + prior_weight * g.squaredNorm();
  }
};

}  // namespace

FeasibleResult SolveFeasible(const Regressor& regressor, const BaseParameters& base, const OlsResult& ols,
                             const Eigen::VectorXd& prior, const FeasibleOptions& options) {
  if (prior.size() != regressor.cols())
    throw ConfigError("feasible estimate: prior has " + std::to_string(prior.size()) + " entries, expected " +
                      std::to_string(regressor.cols()));
  const auto start = std::chrono::steady_clock::now();
  Feasible f{regressor, base, ols, prior, prior.cwiseAbs().cwiseMax(1e-3), 0.0};
  // The prior term is relative to the data term's scale: mean square torque of the OLS fit.
  f.prior_weight = options.prior_weight * std::max(1e-6, ols.residual_rms * ols.residual_rms);
  const Eigen::VectorXd theta0 = f.ToTheta(prior);
  std::vector<double> x(theta0.data(), theta0.data() + theta0.size());
  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x.size()));
  opt.set_min_objective(
      [](unsigned dim, const double* xs, double* grad, void* data) -> double {
        auto& c = *static_cast<Feasible*>(data);
        Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(xs, dim);
        const double v = c.Cost(t);
        ++c.evaluations;
        if (grad) {  // central differences: each evaluation is a 26 x 26 product
          for (unsigned i = 0; i < dim; ++i) {
            const double h = 1e-6 * std::max(1.0, std::fabs(t(i))), ti = t(i);
            t(i) = ti + h;
            const double up = c.Cost(t);
            t(i) = ti - h;
            const double down = c.Cost(t);
            t(i) = ti;
            grad[i] = (up - down) / (2 * h);
          }
        }
        return v;
      },
      &f);
  opt.set_maxeval(options.max_evaluations);
  opt.set_maxtime(options.max_seconds);
  opt.set_ftol_rel(1e-14);
  opt.set_xtol_rel(1e-10);
  double cost = 0;
  try {
    opt.optimize(x, cost);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const std::exception& e) {
    throw Error(std::string("feasible estimate: NLopt failed: ") + e.what());
  }
  FeasibleResult r;
  r.pi = f.ToPi(Eigen::Map<Eigen::VectorXd>(x.data(), x.size()));
  r.pi_b = base.Project(r.pi);
  r.data_cost_increase = (ols.R * (r.pi_b - ols.pi_b)).squaredNorm() / ols.rows;
  r.evaluations = f.evaluations;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

Eigen::VectorXd PseudoInertiaMinEigenvalues(const Regressor& regressor, const Eigen::VectorXd& pi) {
  const int n = regressor.dof(), p = regressor.options().per_joint();
  Eigen::VectorXd out(n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Matrix4d J = PseudoInertia(pi.segment<10>(j * p));
    out(j) = Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(J, Eigen::EigenvaluesOnly).eigenvalues()(0);
  }
  return out;
}

}  // namespace s4c
