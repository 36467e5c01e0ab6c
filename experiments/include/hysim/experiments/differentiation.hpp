#pragma once
// Comparison velocities from measured positions, as the paper's rotor experiment derives x2, x3
// (Section IV-B): numerical differentiation followed by a low-pass filter. The paper names no
// scheme or filter; these are the usual ones, with their frequency responses written down so
// that the phase and gain they add are known (a sine is what the tests feed them).
//
//   Signal theta = measure(truth, encoder, seed);               // uniformly sampled positions
//   Signal v = velocity_from_positions(theta, 20.0);            // central difference, 20 Hz
//                                                               // Butterworth, zero phase
//
// Closed forms on a uniform grid of step h, for x = sin(w t):
//   central difference   (x[k+1] - x[k-1]) / 2h = (sin(w h) / h) cos(w t_k)          (no phase)
//   backward difference  (x[k] - x[k-1]) / h    = (2 sin(w h / 2) / h) cos(w (t_k - h / 2))
//   ButterworthLowPass (bilinear, pre-warped):  H(e^{j w h}) = Ha(j W), W = (2 / h) tan(w h / 2),
//       Ha(s) = wc^2 / (s^2 + sqrt(2) wc s + wc^2), wc = (2 / h) tan(pi fc h):
//       |H| = 1 / sqrt(2) at fc exactly; zero_phase filtering (forward, then backward) gives |H|^2
//       and no phase shift.
#include <complex>

#include "hysim/experiments/signal.hpp"

namespace hysim::experiments {

/// The difference quotient differentiate() takes (closed forms above).
enum class Difference {
  central,   ///< symmetric; one-sided at the two ends. Offline comparison signals.
  backward,  ///< causal (an online estimate); forward difference at the first sample.
};

/// d/dt of every channel; the signal needs at least two samples (any steps: the difference
/// quotients use the actual times).
Signal differentiate(const Signal& signal, Difference scheme = Difference::central);

/// A second-order Butterworth low-pass for one sampling step, by the bilinear transform with the
/// cut-off pre-warped. Each run starts from rest at its first input (as if that value had always
/// been there), so a constant passes unchanged from the first sample.
class ButterworthLowPass {
 public:
  /// ArgumentError unless 0 < cutoff_hz < 1 / (2 step) (below Nyquist) and step > 0.
  ButterworthLowPass(double cutoff_hz, double step);

  /// fc [Hz], where |H| = 1 / sqrt(2) (one pass).
  double cutoff_hz() const { return cutoff_hz_; }
  /// h [s], the sampling step the coefficients are computed for.
  double step() const { return step_; }
  /// H(e^{j 2 pi f h}) from the difference equation's coefficients.
  std::complex<double> response(double frequency_hz) const;
  /// Filters every channel; the signal must be uniformly sampled with this filter's step (to
  /// 1e-6 relative). zero_phase runs it forward and then backward (the response is |H|^2).
  Signal apply(const Signal& signal, bool zero_phase) const;

 private:
  double cutoff_hz_;
  double step_;
  double b0_, b1_, b2_, a1_, a2_;  // y[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 y[k-1] - a2 y[k-2]
};

/// Central difference, then the Butterworth low-pass at cutoff_hz (zero phase unless causal,
/// in which case: backward difference and a forward-only filter, as an online system would).
Signal velocity_from_positions(const Signal& positions, double cutoff_hz, bool causal = false);

}  // namespace hysim::experiments
