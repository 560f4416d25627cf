#pragma once
// Offline signal processing for identification logs, as the paper's group processes them:
// Butterworth low-pass applied forwards and backwards (zero phase), differentiation by
// central differences, trimming. Configure time (allocates).

#include <Eigen/Core>

#include <vector>

namespace s4c {

/// A digital IIR filter b(z)/a(z), a[0] = 1.
struct IirFilter {
  std::vector<double> b, a;
};

/// Butterworth low-pass of `order` (1-8) with cutoff `cutoff_hz` at sample rate `rate_hz`,
/// by the bilinear transform with prewarping (as scipy.signal.butter). Throws ConfigError if
/// the cutoff is not below Nyquist.
IirFilter ButterworthLowPass(int order, double cutoff_hz, double rate_hz);

/// Zero-phase filtering of each column of x: forwards, then backwards, with odd reflection
/// padding of 3 max(len(a), len(b)) samples at both ends and steady-state initial conditions
/// (as scipy.signal.filtfilt). Throws ConfigError if x is shorter than the padding.
Eigen::MatrixXd FiltFilt(const IirFilter& f, const Eigen::MatrixXd& x);

/// Derivative of each column of x sampled every T seconds by central differences:
/// 5-point (x[k-2] - 8 x[k-1] + 8 x[k+1] - x[k+2]) / (12 T) inside, 3-point next to the
/// ends, one-sided at the ends.
Eigen::MatrixXd CentralDifference(const Eigen::MatrixXd& x, double T);

}  // namespace s4c
