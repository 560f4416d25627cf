#pragma once
// Estimation of the base parameters from a stacked base regressor W_b and torques tau.
//
// OLS (eq. 19): pi_b = argmin |W_b pi_b - tau|^2, solved by Householder QR of W_b (never the
// normal equations), with the standard deviation of each parameter from
// cov = sigma^2 (R^T R)^-1, sigma^2 = |residual|^2 / (rows - r).
//
// Physically feasible estimate (Sousa & Cortesao 2014): full standard parameters pi whose
// base projection K pi fits the data, with every body's pseudo-inertia
//   J = [[ tr(L)/2 1 - L, l ], [ l^T, m ]]
// positive definite and every friction coefficient non-negative. Method: a log-Cholesky
// parametrization J = U U^T (U upper triangular with exp() on its diagonal; friction =
// exp()), which makes every point of the search space feasible, so the constrained problem
// becomes unconstrained and NLopt's L-BFGS solves it. Why this rather than an SDP: no SDP
// solver is packaged for Debian with a C++ API we would trust here, and the residual can be
// written exactly in the 26 base coordinates, |W_b pi_b - tau|^2 = |R (pi_b - pi_b_ols)|^2 +
// const, so each evaluation costs a 26 x 26 product regardless of the data length. A small
// pull towards a prior (the URDF's parameters) fixes the directions the data cannot see.

#include <s4c/controller/ident/base_parameters.h>

#include <Eigen/Core>

namespace s4c {

struct OlsResult {
  Eigen::VectorXd pi_b;     ///< estimate
  Eigen::VectorXd std_dev;  ///< standard deviation of each entry
  Eigen::MatrixXd R;        ///< r x r upper factor of W_b (for the feasible step)
  double residual_rms = 0;  ///< RMS of W_b pi_b - tau [N m]
  double condition = 0;     ///< condition number of W_b with unit-norm columns
  int rows = 0;
};

/// OLS by QR. Throws ConfigError if W_b is rank deficient (poor excitation: names the
/// condition number), or if W_b or tau hold a NaN, or sizes differ.
OlsResult SolveOls(const Eigen::MatrixXd& W_b, const Eigen::VectorXd& tau);

struct FeasibleOptions {
  double prior_weight = 1e-6;  ///< relative weight of |pi - pi_prior|^2 against the data term
  int max_evaluations = 20000;
  double max_seconds = 10.0;
};

struct FeasibleResult {
  Eigen::VectorXd pi;        ///< full standard parameters, physically consistent
  Eigen::VectorXd pi_b;      ///< their base projection K pi
  double data_cost_increase = 0;  ///< |R (pi_b - pi_b_ols)|^2 / rows: the extra mean square residual [N^2 m^2]
  int evaluations = 0;
  double seconds = 0;
};

/// The physically feasible estimate. `prior` is a physically consistent standard vector (the
/// URDF's parameters with small positive friction) used as starting point and prior.
FeasibleResult SolveFeasible(const Regressor& regressor, const BaseParameters& base, const OlsResult& ols,
                             const Eigen::VectorXd& prior, const FeasibleOptions& options = {});

/// Smallest eigenvalue of each body's pseudo-inertia of the standard vector pi.
Eigen::VectorXd PseudoInertiaMinEigenvalues(const Regressor& regressor, const Eigen::VectorXd& pi);

}  // namespace s4c
