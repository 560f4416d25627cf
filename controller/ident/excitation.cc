#include <s4c/controller/ident/excitation.h>

#include <nlopt.hpp>

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <random>
#include <string>

namespace s4c {

Eigen::VectorXd LimitViolations(const FourierTrajectory& traj, const ExcitationLimits& limits, int samples) {
  const int n = traj.dof();
  Eigen::VectorXd v = Eigen::VectorXd::Constant(4 * n, -std::numeric_limits<double>::infinity());
  JointVector q, dq, ddq;
  for (int s = 0; s < samples; ++s) {
    traj.Evaluate(traj.period() * s / samples, &q, &dq, &ddq);
    for (int i = 0; i < n; ++i) {
      v(4 * i) = std::max(v(4 * i), q(i) - limits.upper(i));
      v(4 * i + 1) = std::max(v(4 * i + 1), limits.lower(i) - q(i));
      v(4 * i + 2) = std::max(v(4 * i + 2), std::fabs(dq(i)) - limits.velocity(i));
      v(4 * i + 3) = std::max(v(4 * i + 3), std::fabs(ddq(i)) - limits.acceleration(i));
    }
  }
  return v;
}

double ExcitationCondition(const FourierTrajectory& traj, Regressor& regressor, const BaseParameters& base,
                           int samples) {
  const int n = traj.dof();
  RegressorMatrix Y(n, regressor.cols());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(base.count(), base.count());
  JointVector q, dq, ddq;
  for (int s = 0; s < samples; ++s) {
    traj.Evaluate(traj.period() * (s + 0.5) / samples, &q, &dq, &ddq);
    if (regressor.Compute(q, dq, ddq, &Y) != Status::kOk) return std::numeric_limits<double>::infinity();
    const Eigen::MatrixXd Yb = base.Select(Y);
    G.noalias() += Yb.transpose() * Yb;
  }
  // cond(W_b) = sqrt(cond(W_b^T W_b)).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(base.count() - 1);
  return lo > 0 ? std::sqrt(hi / lo) : std::numeric_limits<double>::infinity();
}

namespace {

// Scales the harmonics of `traj` about q0 by s (all joints, or only joint `joint`).
FourierTrajectory Scaled(const FourierTrajectory& t, double s, int joint = -1) {
  FourierTrajectory r = t;
  if (joint < 0) {
    r.a *= s;
    r.b *= s;
  } else {
    r.a.row(joint) *= s;
    r.b.row(joint) *= s;
  }
  return r;
}

// Largest s in [0, 1] (by bisection) keeping Scaled(t, s, joint) inside the limits: all
// constraints, or only joint `joint`'s (each joint's limits involve its own coefficients only).
double FeasibleScale(const FourierTrajectory& t, const ExcitationLimits& limits, int joint = -1) {
  auto violation = [&](double s) {
    const Eigen::VectorXd v = LimitViolations(Scaled(t, s, joint), limits);
    return joint < 0 ? v.maxCoeff() : v.segment<4>(4 * joint).maxCoeff();
  };
  if (violation(1.0) <= 0) return 1.0;
  if (violation(0.0) > 0) return 0.0;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (violation(mid) <= 0 ? lo : hi) = mid;
  }
  return lo;
}

Eigen::VectorXd ToFree(const FourierTrajectory& t) {
  const int n = t.dof(), N = t.harmonics(), per = 1 + 2 * (N - 1);
  Eigen::VectorXd x(n * per);
  for (int i = 0; i < n; ++i) {
    x(i * per) = t.q0(i);
    for (int l = 2; l <= N; ++l) {
      x(i * per + l - 1) = t.a(i, l - 1);
      x(i * per + N - 1 + l - 1) = t.b(i, l - 1);
    }
  }
  return x;
}

}  // namespace

FourierTrajectory RandomTrajectory(const ExcitationLimits& limits, int harmonics, double w_f, unsigned seed) {
  const int n = static_cast<int>(limits.lower.size());
  limits.Validate(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int per = 1 + 2 * (harmonics - 1);
  Eigen::VectorXd x(n * per);
  for (int i = 0; i < n; ++i) {
    const double mid = 0.5 * (limits.lower(i) + limits.upper(i)), half = 0.5 * (limits.upper(i) - limits.lower(i));
    x(i * per) = mid + 0.3 * half * u(rng);
    for (int k = 1; k < per; ++k) x(i * per + k) = limits.velocity(i) * u(rng);
  }
  FourierTrajectory t = FourierTrajectory::FromFree(x, n, harmonics, w_f);
  // Each joint as large as its own limits allow (90 %), so that every joint is well excited;
  // scaling the harmonics keeps q0 as the centre.
  for (int i = 0; i < n; ++i) {
    const double s = FeasibleScale(t, limits, i);
    if (s <= 0) throw ConfigError("random trajectory: joint " + std::to_string(i + 1) + "'s offset leaves its limits");
    t = Scaled(t, 0.9 * s, i);
  }
  return t;
}

ExcitationResult OptimizeExcitation(Regressor& regressor, const BaseParameters& base, const ExcitationLimits& limits,
                                    const ExcitationOptions& options, const std::function<void(int, double)>& progress) {
  const int n = regressor.dof();
  limits.Validate(n);
  if (options.harmonics < 2) throw ConfigError("excitation: need at least 2 harmonics");
  const auto start = std::chrono::steady_clock::now();
  // Start from the best of a few random feasible trajectories.
  FourierTrajectory best;
  double best_cond = std::numeric_limits<double>::infinity();
  for (unsigned k = 0; k < 8; ++k) {
    const FourierTrajectory t = RandomTrajectory(limits, options.harmonics, options.w_f, options.seed * 101 + k);
    const double c = ExcitationCondition(t, regressor, base, options.condition_samples);
    if (c < best_cond) {
      best_cond = c;
      best = t;
    }
  }
  ExcitationResult result;
  result.initial_condition_number = best_cond;

  struct Context {
    Regressor& regressor;
    const BaseParameters& base;
    const ExcitationLimits& limits;
    const ExcitationOptions& options;
    const std::function<void(int, double)>& progress;
    int n, evaluations = 0;
    double best = std::numeric_limits<double>::infinity();
  } ctx{regressor, base, limits, options, progress, n};

  const Eigen::VectorXd x0 = ToFree(best);
  std::vector<double> x(x0.data(), x0.data() + x0.size());
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(x.size()));
  opt.set_min_objective(
      [](unsigned dim, const double* xs, double*, void* data) -> double {
        auto& c = *static_cast<Context*>(data);
        const Eigen::Map<const Eigen::VectorXd> xv(xs, dim);
        const FourierTrajectory t = FourierTrajectory::FromFree(xv, c.n, c.options.harmonics, c.options.w_f);
        const double cond = ExcitationCondition(t, c.regressor, c.base, c.options.condition_samples);
        ++c.evaluations;
        if (cond < c.best && LimitViolations(t, c.limits).maxCoeff() <= 0) c.best = cond;
        if (c.progress && c.evaluations % 200 == 0) c.progress(c.evaluations, c.best);
        return std::isfinite(cond) ? std::log(cond) : 1e3;
      },
      &ctx);
  opt.add_inequality_mconstraint(
      [](unsigned m, double* out, unsigned dim, const double* xs, double*, void* data) {
        auto& c = *static_cast<Context*>(data);
        const Eigen::Map<const Eigen::VectorXd> xv(xs, dim);
        const Eigen::VectorXd v =
            LimitViolations(FourierTrajectory::FromFree(xv, c.n, c.options.harmonics, c.options.w_f), c.limits);
        for (unsigned i = 0; i < m; ++i) out[i] = v(i);
      },
      &ctx, std::vector<double>(4 * n, 1e-9));
  opt.set_maxeval(options.max_evaluations);
  opt.set_maxtime(options.max_seconds);
  opt.set_xtol_rel(1e-6);
  // Initial step: a fraction of the coefficient scale.
  std::vector<double> step(x.size());
  for (size_t i = 0; i < x.size(); ++i) step[i] = 0.05 * std::max(0.1, std::fabs(x[i]));
  opt.set_initial_step(step);
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    // Converged as far as floating point allows; x holds the last point.
  } catch (const std::exception& e) {
    throw Error(std::string("excitation: NLopt failed: ") + e.what());
  }
  FourierTrajectory t = FourierTrajectory::FromFree(Eigen::Map<Eigen::VectorXd>(x.data(), x.size()), n,
                                                    options.harmonics, options.w_f);
  // COBYLA may end marginally outside; pull the harmonics in until the limits hold.
  const double s = FeasibleScale(t, limits);
  if (s < 1.0) t = Scaled(t, s * 0.999);
  const double cond = ExcitationCondition(t, regressor, base, options.condition_samples);
  if (cond < best_cond) {
    result.trajectory = t;
    result.condition_number = cond;
  } else {
    result.trajectory = best;
    result.condition_number = best_cond;
  }
  result.evaluations = ctx.evaluations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace s4c
