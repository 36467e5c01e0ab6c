#include "hysim/observers/sampled_lure_observer.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

SampledLureObserver::SampledLureObserver(LureObserver observer, double h, SampledLureOptions options)
    : observer_(std::move(observer)), system_(observer_.observer_system()), h_(h), options_(options) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw ArgumentError(fmt::format("SampledLureObserver: the sample period h must be finite and > 0, got {}", h));
  if (options.max_sweeps < 1 || !(options.tolerance > 0.0))
    throw ArgumentError(fmt::format("SampledLureObserver: max_sweeps must be >= 1 and tolerance > 0, got {} and {}",
                                    options.max_sweeps, options.tolerance));
  const int n = system_.state_dim(), l = system_.multiplier_dim();
  const Eigen::FullPivLU<Matrix> lu(Matrix::Identity(n, n) - h * system_.A);
  if (!lu.isInvertible())
    throw ModelError(fmt::format("SampledLureObserver: I - h (A - L C) is singular for h = {}", h));
  propagate_ = lu.inverse();
  input_gain_ = h * propagate_ * system_.B;
  WG_ = h * propagate_ * system_.G;
  M_ = system_.H * WG_;
  for (int i = 0; i < l; ++i)
    if (!(M_(i, i) > 0.0))
      throw ModelError(fmt::format(
          "SampledLureObserver: entry ({0},{0}) of M = h (H - K C) W G is {1:.6g}, not > 0: the multiplier does not oppose "
          "v_hat, so the step problem has no unique solution (check K and the passivity condition G^T P = H - K C)",
          i, M_(i, i)));
  phase_names_ = observer_.map().phase_names();
  held_.setZero(system_.input_dim());
  x_free_.setZero(n);
  v_free_.setZero(l);
  v_.setZero(l);
}

SampledObserverState SampledLureObserver::make_state(const Vector& xhat0, const Vector& y0, const Vector& u0,
                                                     double t0) const {
  const int n = system_.state_dim(), m = observer_.plant().input_dim(), p = observer_.plant().output_dim();
  if (xhat0.size() != n || y0.size() != p || u0.size() != m)
    throw ArgumentError(fmt::format(
        "SampledLureObserver::make_state: xhat0 has {} entries (need n = {}), y0 {} (need p = {}), u0 {} (need m = {})",
        xhat0.size(), n, y0.size(), p, u0.size(), m));
  if (!xhat0.allFinite() || !y0.allFinite() || !u0.allFinite() || !std::isfinite(t0))
    throw ArgumentError("SampledLureObserver::make_state: xhat0, y0, u0 or t0 is not finite");
  Vector uy(m + p);
  uy << u0, y0;
  const Vector v = system_.H * xhat0 + system_.D * uy;
  SampledObserverState state;
  state.t = t0;
  state.xhat = xhat0;
  state.multiplier.resize(v.size());
  observer_.map().selection(v, state.multiplier);
  state.mode = observer_.map().phase(v);
  return state;
}

SampledLureStepReport SampledLureObserver::step(SampledObserverState& state, ConstVectorRef y, ConstVectorRef u) {
  const int n = system_.state_dim(), l = system_.multiplier_dim();
  const int m = observer_.plant().input_dim(), p = observer_.plant().output_dim();
  if (y.size() != p || u.size() != m)
    throw ArgumentError(fmt::format("SampledLureObserver::step: y has {} entries (need p = {}), u has {} (need m = {})",
                                    y.size(), p, u.size(), m));
  if (!y.allFinite() || !u.allFinite())
    throw ArgumentError(fmt::format("SampledLureObserver::step: the sample at t = {} has a non-finite y or u", state.t));
  if (state.xhat.size() != n || state.multiplier.size() != l)
    throw ArgumentError("SampledLureObserver::step: the state was not made by this observer's make_state");
  if (m > 0) held_.head(m) = u;
  held_.tail(p) = y;
  // Coefficient-wise products for the small systems observers run on (no GEMV kernel dispatch).
  if (propagate_.size() <= 256) {
    x_free_.noalias() = propagate_.lazyProduct(state.xhat) + input_gain_.lazyProduct(held_);
    v_free_.noalias() = system_.H.lazyProduct(x_free_) + system_.D.lazyProduct(held_);
  } else {
    x_free_.noalias() = propagate_ * state.xhat;
    x_free_.noalias() += input_gain_ * held_;
    v_free_.noalias() = system_.H * x_free_;
    v_free_.noalias() += system_.D * held_;
  }

  const DiagonalMap& rho = observer_.map();
  Vector& w = state.multiplier;
  SampledLureStepReport report;
  if (l == 1) {
    v_[0] = rho.component(0).resolvent(M_(0, 0), v_free_[0]);
    w[0] = (v_free_[0] - v_[0]) / M_(0, 0);
  } else {
    // Gauss-Seidel: v_i + M_ii w_i = v_free_i - sum_{j != i} M_ij w_j, w_i in rho_i(v_i).
    const double scale = 1.0 + v_free_.cwiseAbs().maxCoeff();
    report.converged = false;
    for (int sweep = 1; sweep <= options_.max_sweeps; ++sweep) {
      for (int i = 0; i < l; ++i) {
        const double target = v_free_[i] - M_.row(i).dot(w) + M_(i, i) * w[i];
        v_[i] = rho.component(i).resolvent(M_(i, i), target);
        w[i] = (target - v_[i]) / M_(i, i);
      }
      report.sweeps = sweep;
      double residual = 0.0;  // only the rows already swept past can be off: recompute all
      for (int i = 0; i < l; ++i) residual = std::max(residual, std::abs(v_[i] - v_free_[i] + M_.row(i).dot(w)));
      report.residual = residual;
      if (residual <= options_.tolerance * scale) {
        report.converged = true;
        break;
      }
    }
  }
  if (WG_.size() <= 256) {
    state.xhat.noalias() = x_free_ - WG_.lazyProduct(w);
  } else {
    state.xhat = x_free_;
    state.xhat.noalias() -= WG_ * w;
  }
  state.t += h_;
  ++state.steps;
  const std::size_t phase = rho.phase(v_);
  if (phase != state.mode) {
    state.mode = phase;
    ++state.mode_switches;
  }
  return report;
}

}  // namespace hysim
