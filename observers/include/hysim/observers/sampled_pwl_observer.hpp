#pragma once
// The switched PWL observer (2) (pwl_observer.hpp) as it runs on a computer next to an
// experiment: one call per sample of period h, fed the measured y_k and the applied u_k, both
// held constant over [t_k, t_k + h) (zero-order hold). Over the sample the observer is linear in
// the mode j of its own estimate at t_k (the region of xhat_k), so the step is its exact
// discretisation:
//
//   xhat_{k+1} = Phi_j xhat_k + Gamma_j [u_k; y_k],
//   Phi_j = exp((A_j - L_j C) h),   Gamma_j = int_0^h exp((A_j - L_j C) s) ds [B  L_j],
//
// computed once per mode (matrix exponential of the augmented matrix). Against the continuous
// observer fed the continuous y, the only errors are the hold of (u, y) and a mode switch taking
// effect at the next sample: O(h) in all.
//
//   SampledPwlObserver observer(PwlSystem::from(beam), {L1, L2}, /*h=*/1e-4);
//   SampledObserverState s = observer.make_state(xhat0);
//   for (...) { observer.step(s, y_measured, u_applied); use(s.xhat); }   // allocates nothing
#include <vector>

#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/observers/pwl_observer.hpp"
#include "hysim/observers/sampled_observer_state.hpp"

namespace hysim {

/// The switched observer (2) stepped once per sample, by its exact zero-order-hold discretisation in the estimate's mode.
class SampledPwlObserver {
 public:
  /// Throws ModelError for an invalid system or gains (number, shape, finiteness), ArgumentError
  /// for h not finite and > 0.
  SampledPwlObserver(PwlSystem plant, std::vector<Matrix> gains, double h);

  /// The state at (t0, xhat0), its mode the region of xhat0. Throws ArgumentError for a wrong size,
  /// a non-finite entry, or an xhat0 inside no region.
  SampledObserverState make_state(const Vector& xhat0, double t0 = 0.0) const;

  /// Advances `state` by one sample: t += h. Throws ArgumentError for y or u of the wrong size or
  /// not finite, a state of the wrong size, ModelError if the new estimate lies inside no region.
  /// Allocation-free.
  void step(SampledObserverState& state, ConstVectorRef y, ConstVectorRef u);

  /// h [s], the period every step() advances by.
  double sample_period() const { return h_; }
  /// The plant whose matrices and regions the observer uses.
  const PwlSystem& system() const { return plant_; }
  /// L_j, one n x p gain per mode.
  const std::vector<Matrix>& gains() const { return gains_; }
  /// Phi_j and Gamma_j of mode j (for inspection and tests).
  const Matrix& transition_matrix(int mode) const { return phi_.at(static_cast<std::size_t>(mode)); }
  /// Gamma_j of mode j, n x (m + p): what multiplies [u_k; y_k]. Throws std::out_of_range for a mode that does not exist.
  const Matrix& input_matrix(int mode) const { return gamma_.at(static_cast<std::size_t>(mode)); }

 private:
  PwlSystem plant_;
  std::vector<Matrix> gains_;
  double h_;
  std::vector<Matrix> phi_, gamma_;
  std::vector<Matrix> step_;  // [Phi_j  Gamma_j]: one product per sample
  Vector stacked_, next_;     // [xhat; u; y], the next estimate
  std::vector<double> side_;  // H_b . xhat per boundary: computed once, not once per mode

  int mode_of_estimate(ConstVectorRef x);  // PwlSystem::mode_of, with each boundary's product computed once
};

}  // namespace hysim
