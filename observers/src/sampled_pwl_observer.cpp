#include "hysim/observers/sampled_pwl_observer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "hysim/core/errors.hpp"

namespace hysim {

SampledPwlObserver::SampledPwlObserver(PwlSystem plant, std::vector<Matrix> gains, double h)
    : plant_(std::move(plant)), gains_(std::move(gains)), h_(h) {
  plant_.validate();
  check_pwl_gains(plant_, gains_, "SampledPwlObserver");
  if (!(h > 0.0) || !std::isfinite(h))
    throw ArgumentError(fmt::format("SampledPwlObserver: the sample period h must be finite and > 0, got {}", h));
  const int n = plant_.state_dim(), m = plant_.input_dim(), p = plant_.output_dim();
  for (int j = 0; j < plant_.mode_count(); ++j) {
    const Matrix& L = gains_[static_cast<std::size_t>(j)];
    // exp([A_cl E; 0 0] h) = [Phi Gamma; 0 I]: the zero-order-hold discretisation in one exponential.
    Matrix augmented = Matrix::Zero(n + m + p, n + m + p);
    augmented.topLeftCorner(n, n) = plant_.A[static_cast<std::size_t>(j)] - L * plant_.C;
    if (m > 0) augmented.block(0, n, n, m) = plant_.B;
    augmented.block(0, n + m, n, p) = L;
    const Matrix exponential = (augmented * h).exp();
    if (!exponential.allFinite())
      throw ModelError(fmt::format("SampledPwlObserver: exp((A_{0} - L_{0} C) h) overflows for h = {1}", j + 1, h));
    phi_.push_back(exponential.topLeftCorner(n, n));
    gamma_.push_back(exponential.topRightCorner(n, m + p));
  }
  held_.setZero(m + p);
  next_.setZero(n);
}

SampledObserverState SampledPwlObserver::make_state(const Vector& xhat0, double t0) const {
  if (xhat0.size() != plant_.state_dim())
    throw ArgumentError(fmt::format("SampledPwlObserver::make_state: xhat0 has {} entries but the system has n = {}",
                                    xhat0.size(), plant_.state_dim()));
  if (!xhat0.allFinite() || !std::isfinite(t0))
    throw ArgumentError("SampledPwlObserver::make_state: xhat0 or t0 is not finite");
  const int mode = plant_.mode_of(xhat0);
  if (mode < 0) throw ArgumentError("SampledPwlObserver::make_state: xhat0 lies inside no region of the PWL system");
  SampledObserverState state;
  state.t = t0;
  state.xhat = xhat0;
  state.mode = static_cast<std::size_t>(mode);
  return state;
}

void SampledPwlObserver::step(SampledObserverState& state, ConstVectorRef y, ConstVectorRef u) {
  const int n = plant_.state_dim(), m = plant_.input_dim(), p = plant_.output_dim();
  if (y.size() != p || u.size() != m)
    throw ArgumentError(fmt::format("SampledPwlObserver::step: y has {} entries (need p = {}), u has {} (need m = {})",
                                    y.size(), p, u.size(), m));
  if (!y.allFinite() || !u.allFinite())
    throw ArgumentError(fmt::format("SampledPwlObserver::step: the sample at t = {} has a non-finite y or u", state.t));
  if (state.xhat.size() != n || state.mode >= static_cast<std::size_t>(plant_.mode_count()))
    throw ArgumentError("SampledPwlObserver::step: the state was not made by this observer's make_state");
  if (m > 0) held_.head(m) = u;
  held_.tail(p) = y;
  next_.noalias() = phi_[state.mode] * state.xhat;
  next_.noalias() += gamma_[state.mode] * held_;
  state.xhat = next_;
  state.t += h_;
  ++state.steps;
  const int mode = plant_.mode_of(state.xhat);
  if (mode < 0)
    throw ModelError(fmt::format("SampledPwlObserver::step: the estimate at t = {} lies inside no region", state.t));
  if (static_cast<std::size_t>(mode) != state.mode) {
    state.mode = static_cast<std::size_t>(mode);
    ++state.mode_switches;
  }
}

}  // namespace hysim
