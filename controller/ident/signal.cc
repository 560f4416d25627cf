#include <s4c/controller/ident/signal.h>

#include <s4c/controller/common.h>

#include <Eigen/Dense>

#include <cmath>
#include <complex>
#include <string>

namespace s4c {
namespace {

using Complex = std::complex<double>;

// Coefficients of prod (z - r_i), highest power first.
std::vector<Complex> Poly(const std::vector<Complex>& roots) {
  std::vector<Complex> c{1.0};
  for (const Complex& r : roots) {
    std::vector<Complex> next(c.size() + 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= r * c[i];
    }
    c = next;
  }
  return c;
}

// One pass of the direct-form II transposed filter with initial state z (size n-1).
void Filter(const IirFilter& f, const std::vector<double>& z0, double scale, std::vector<double>& x) {
  const size_t n = f.a.size();
  std::vector<double> z(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) z[i] = z0[i] * scale;
  for (double& v : x) {
    const double in = v;
    const double out = f.b[0] * in + (n > 1 ? z[0] : 0.0);
    for (size_t i = 0; i + 1 < n; ++i)
      z[i] = f.b[i + 1] * in - f.a[i + 1] * out + (i + 2 < n ? z[i + 1] : 0.0);
    v = out;
  }
}

// Steady-state initial conditions for a unit step (scipy.signal.lfilter_zi).
std::vector<double> StepInitialState(const IirFilter& f) {
  const int n = static_cast<int>(f.a.size());
  if (n < 2) return {};
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n - 1, n - 1);
  Eigen::VectorXd B(n - 1);
  // Companion form: I - A^T with A's first column -a[1:], superdiagonal identity.
  for (int i = 0; i < n - 1; ++i) {
    A(i, 0) += f.a[i + 1];
    if (i + 1 < n - 1) A(i, i + 1) -= 1.0;
    B(i) = f.b[i + 1] - f.a[i + 1] * f.b[0];
  }
  const Eigen::VectorXd zi = A.lu().solve(B);
  return std::vector<double>(zi.data(), zi.data() + zi.size());
}

}  // namespace

IirFilter ButterworthLowPass(int order, double cutoff_hz, double rate_hz) {
  if (order < 1 || order > 8) throw ConfigError("butterworth: order " + std::to_string(order) + " outside 1..8");
  if (!(cutoff_hz > 0) || !(cutoff_hz < rate_hz / 2))
    throw ConfigError("butterworth: cutoff " + std::to_string(cutoff_hz) + " Hz must lie in (0, " +
                      std::to_string(rate_hz / 2) + ") Hz (Nyquist)");
  const double fs = 2.0;  // bilinear transform with T = 1/fs on the normalized frequency
  const double warped = 2.0 * fs * std::tan(M_PI * cutoff_hz / rate_hz);
  std::vector<Complex> poles, zeros;
  for (int k = 0; k < order; ++k) {
    const double theta = M_PI * (2.0 * k + 1.0 + order) / (2.0 * order);
    const Complex p = warped * Complex(std::cos(theta), std::sin(theta));  // analog pole, left half plane
    poles.push_back((2.0 * fs + p) / (2.0 * fs - p));
    zeros.push_back(-1.0);
  }
  const std::vector<Complex> a = Poly(poles), b = Poly(zeros);
  IirFilter f;
  double sum_a = 0, sum_b = 0;
  for (const auto& c : a) {
    f.a.push_back(c.real());
    sum_a += c.real();
  }
  for (const auto& c : b) {
    f.b.push_back(c.real());
    sum_b += c.real();
  }
  for (double& c : f.b) c *= sum_a / sum_b;  // unit gain at DC
  return f;
}

Eigen::MatrixXd FiltFilt(const IirFilter& f, const Eigen::MatrixXd& x) {
  const int pad = 3 * static_cast<int>(std::max(f.a.size(), f.b.size()));
  const int n = static_cast<int>(x.rows());
  if (n <= pad)
    throw ConfigError("filtfilt: " + std::to_string(n) + " samples, need more than " + std::to_string(pad));
  const std::vector<double> zi = StepInitialState(f);
  Eigen::MatrixXd y(x.rows(), x.cols());
  for (int c = 0; c < x.cols(); ++c) {
    std::vector<double> ext(n + 2 * pad);
    for (int i = 0; i < pad; ++i) {
      ext[i] = 2 * x(0, c) - x(pad - i, c);
      ext[n + pad + i] = 2 * x(n - 1, c) - x(n - 2 - i, c);
    }
    for (int i = 0; i < n; ++i) ext[pad + i] = x(i, c);
    Filter(f, zi, ext.front(), ext);
    std::reverse(ext.begin(), ext.end());
    Filter(f, zi, ext.front(), ext);
    std::reverse(ext.begin(), ext.end());
    for (int i = 0; i < n; ++i) y(i, c) = ext[pad + i];
  }
  return y;
}

Eigen::MatrixXd CentralDifference(const Eigen::MatrixXd& x, double T) {
  const int n = static_cast<int>(x.rows());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(x.rows(), x.cols());
  if (n < 2) return d;
  for (int k = 0; k < n; ++k) {
    if (k >= 2 && k + 2 < n)
      d.row(k) = (x.row(k - 2) - 8 * x.row(k - 1) + 8 * x.row(k + 1) - x.row(k + 2)) / (12 * T);
    else if (k >= 1 && k + 1 < n)
      d.row(k) = (x.row(k + 1) - x.row(k - 1)) / (2 * T);
    else if (k == 0)
      d.row(k) = (x.row(1) - x.row(0)) / T;
    else
      d.row(k) = (x.row(n - 1) - x.row(n - 2)) / T;
  }
  return d;
}

}  // namespace s4c
