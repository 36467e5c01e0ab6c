#include "hysim/experiments/differentiation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "hysim/core/errors.hpp"

namespace hysim::experiments {

Signal differentiate(const Signal& signal, Difference scheme) {
  signal.validate("differentiate: signal");
  const Eigen::Index n = signal.samples();
  if (n < 2) {
    throw ArgumentError("differentiate: needs at least two samples");
  }
  const Vector& t = signal.time;
  const Matrix& x = signal.values;
  Signal out{t, Matrix(x.rows(), n)};
  out.values.col(0) = (x.col(1) - x.col(0)) / (t[1] - t[0]);
  for (Eigen::Index k = 1; k < n; ++k) {
    if (scheme == Difference::backward || k == n - 1) {
      out.values.col(k) = (x.col(k) - x.col(k - 1)) / (t[k] - t[k - 1]);
    } else {
      out.values.col(k) = (x.col(k + 1) - x.col(k - 1)) / (t[k + 1] - t[k - 1]);
    }
  }
  return out;
}

ButterworthLowPass::ButterworthLowPass(double cutoff_hz, double step) : cutoff_hz_(cutoff_hz), step_(step) {
  if (!(std::isfinite(step) && step > 0.0)) {
    throw ArgumentError(fmt::format("ButterworthLowPass: step = {} must be finite and > 0", step));
  }
  if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 / step)) {
    throw ArgumentError(fmt::format("ButterworthLowPass: cut-off {} Hz must lie in (0, {}) Hz, the Nyquist "
                                    "frequency of step {} s",
                                    cutoff_hz, 0.5 / step, step));
  }
  // s = (2/h)(z-1)/(z+1) substituted into wc^2 / (s^2 + sqrt2 wc s + wc^2), with K = tan(pi fc h).
  const double k = std::tan(std::numbers::pi * cutoff_hz * step);
  const double k2 = k * k;
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k2);
  b0_ = k2 * norm;
  b1_ = 2.0 * b0_;
  b2_ = b0_;
  a1_ = 2.0 * (k2 - 1.0) * norm;
  a2_ = (1.0 - std::numbers::sqrt2 * k + k2) * norm;
}

std::complex<double> ButterworthLowPass::response(double frequency_hz) const {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * std::numbers::pi * frequency_hz * step_);  // z^-1
  return (b0_ + b1_ * z1 + b2_ * z1 * z1) / (1.0 + a1_ * z1 + a2_ * z1 * z1);
}

Signal ButterworthLowPass::apply(const Signal& signal, bool zero_phase) const {
  const double h = signal.uniform_step("ButterworthLowPass::apply: signal");
  if (std::abs(h - step_) > 1e-6 * step_) {
    throw ArgumentError(fmt::format("ButterworthLowPass::apply: the signal's step {} s is not the filter's {} s", h,
                                    step_));
  }
  Signal out = signal;
  const Eigen::Index n = signal.samples();
  auto run = [&](Eigen::Index i, bool backwards) {
    auto at = [&](Eigen::Index k) -> double& { return out.values(i, backwards ? n - 1 - k : k); };
    const double rest = at(0);
    double x1 = rest, x2 = rest, y1 = rest, y2 = rest;  // at rest at the first value: DC gain 1
    for (Eigen::Index k = 0; k < n; ++k) {
      const double x = at(k);
      const double y = b0_ * x + b1_ * x1 + b2_ * x2 - a1_ * y1 - a2_ * y2;
      x2 = x1;
      x1 = x;
      y2 = y1;
      y1 = y;
      at(k) = y;
    }
  };
  for (Eigen::Index i = 0; i < out.channels(); ++i) {
    run(i, false);
    if (zero_phase) {
      run(i, true);
    }
  }
  return out;
}

Signal velocity_from_positions(const Signal& positions, double cutoff_hz, bool causal) {
  const double h = positions.uniform_step("velocity_from_positions: positions");
  const Signal rate = differentiate(positions, causal ? Difference::backward : Difference::central);
  return ButterworthLowPass(cutoff_hz, h).apply(rate, !causal);
}

}  // namespace hysim::experiments
