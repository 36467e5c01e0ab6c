#include "hysim/observers/sampled_lure_observer.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

void check_sampled_lure_arguments(double h, const SampledLureOptions& options) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw ArgumentError(fmt::format("SampledLureObserver: the sample period h must be finite and > 0, got {}", h));
  if (options.max_iterations < 1 || !(options.tolerance > 0.0))
    throw ArgumentError(fmt::format("SampledLureObserver: max_iterations must be >= 1 and tolerance > 0, got {} and {}",
                                    options.max_iterations, options.tolerance));
}

// The step operator of the observer's inclusion, with the observer's reading of a refusal: its
// A is A - L C and its H is H - K C, so the gains are what to check.
MoreauStepOperator observer_step_operator(const LureSystem& system, double h, const SampledLureOptions& options) {
  check_sampled_lure_arguments(h, options);
  try {
    return make_moreau_step_operator(system, h, 1.0, "SampledLureObserver");
  } catch (const ModelError& e) {
    throw ModelError(fmt::format(
        "{} (for the observer A is A - L C and H is H - K C: check L, K and the passivity condition G^T P = H - K C)",
        e.what()));
  }
}

}  // namespace

SampledLureObserver::SampledLureObserver(LureObserver observer, double h, SampledLureOptions options)
    : observer_(std::move(observer)), system_(observer_.observer_inclusion().system), h_(h), options_(options),
      op_(observer_step_operator(system_, h, options)),
      solver_(observer_.plant().map, options.max_iterations, options.tolerance) {
  const int n = system_.state_dim(), l = system_.multiplier_dim();
  phase_names_ = observer_.plant().map.phase_names();
  held_.setZero(system_.input_dim());
  x_free_.setZero(n);
  x_next_.setZero(n);
  v_free_.setZero(l);
  v_.setZero(l);
  lambda_.setZero(l);
  regions_.assign(static_cast<std::size_t>(l), 0);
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
  observer_.plant().map.selection(v, state.multiplier);
  state.mode = observer_.plant().map.phase(v);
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

  // The Moreau step with theta = 1: u_theta = u_next = the held (u, y).
  op_.predict(system_, state.xhat, held_, held_, x_free_, v_free_);
  lambda_ = state.multiplier;  // the Newton start; the state changes only once the solve converged
  const MoreauStepSolverReport solved = solver_.solve(op_, v_free_, v_, lambda_);
  const SampledLureStepReport report{solved.converged, solved.iterations, solved.residual};
  if (!solved.converged) return report;
  const DiagonalMap& rho = observer_.plant().map;
  op_.correct(x_free_, lambda_, x_next_);
  rho.regions(v_, regions_);
  op_.impose_stuck(system_, regions_, v_, held_, x_next_);
  state.xhat = x_next_;
  state.multiplier = lambda_;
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
