#include "hysim/observers/sampled_pwl_observer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// out = T z for T with N rows, column by column into a fixed-size accumulator that stays in
// registers (unrolled and vectorized; a dynamic-size product pays a kernel dispatch or a strided
// row walk that cost more than the product itself at the sizes observers run on).
template <int N>
void multiply_fixed_rows(const Matrix& T, const Vector& z, Vector& out) {
  using Column = Eigen::Matrix<double, N, 1>;
  Column acc = Eigen::Map<const Column>(T.data()) * z[0];
  for (Eigen::Index k = 1; k < z.size(); ++k) acc += Eigen::Map<const Column>(T.data() + k * N) * z[k];
  Eigen::Map<Column>(out.data()) = acc;
}

void multiply_small(const Matrix& T, const Vector& z, Vector& out) {
  switch (T.rows()) {
    case 1: return multiply_fixed_rows<1>(T, z, out);
    case 2: return multiply_fixed_rows<2>(T, z, out);
    case 3: return multiply_fixed_rows<3>(T, z, out);
    case 4: return multiply_fixed_rows<4>(T, z, out);
    case 5: return multiply_fixed_rows<5>(T, z, out);
    case 6: return multiply_fixed_rows<6>(T, z, out);
    case 7: return multiply_fixed_rows<7>(T, z, out);
    case 8: return multiply_fixed_rows<8>(T, z, out);
    default: out.noalias() = T * z;
  }
}

}  // namespace

SampledPwlObserver::SampledPwlObserver(PwlSystem plant, std::vector<Matrix> gains, double h)
    : plant_(std::move(plant)), gains_(std::move(gains)), h_(h) {
  const std::vector<PwlObserverMode> modes = pwl_observer_modes(plant_, gains_, "SampledPwlObserver");
  if (!(h > 0.0) || !std::isfinite(h))
    throw ArgumentError(fmt::format("SampledPwlObserver: the sample period h must be finite and > 0, got {}", h));
  const int n = plant_.state_dim(), m = plant_.input_dim(), p = plant_.output_dim();
  for (int j = 0; j < plant_.mode_count(); ++j) {
    const PwlObserverMode& mode = modes[static_cast<std::size_t>(j)];
    // exp([A_cl E; 0 0] h) = [Phi Gamma; 0 I] with E = [B L_j]: the zero-order-hold discretisation
    // in one exponential.
    Matrix augmented = Matrix::Zero(n + m + p, n + m + p);
    augmented.topLeftCorner(n, n) = mode.A_cl;
    if (m > 0) augmented.block(0, n, n, m) = mode.B;
    augmented.block(0, n + m, n, p) = mode.L;
    const Matrix exponential = (augmented * h).exp();
    if (!exponential.allFinite())
      throw ModelError(fmt::format("SampledPwlObserver: exp((A_{0} - L_{0} C) h) overflows for h = {1}", j + 1, h));
    phi_.push_back(exponential.topLeftCorner(n, n));
    gamma_.push_back(exponential.topRightCorner(n, m + p));
    step_.push_back(exponential.topRows(n));
  }
  stacked_.setZero(n + m + p);
  side_.assign(plant_.boundaries.size(), 0.0);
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
  stacked_.head(n) = state.xhat;
  if (m > 0) stacked_.segment(n, m) = u;
  stacked_.tail(p) = y;
  multiply_small(step_[state.mode], stacked_, next_);
  state.xhat = next_;
  state.t += h_;
  ++state.steps;
  const int mode = mode_of_estimate(state.xhat);
  if (mode < 0 && !state.xhat.allFinite())
    throw ModelError(fmt::format("SampledPwlObserver::step: the estimate diverged (not finite) at t = {} after {} steps: "
                                 "with these gains the sampled observer is unstable (are they certified? is h small enough?)",
                                 state.t, state.steps));
  if (mode < 0)
    throw ModelError(fmt::format("SampledPwlObserver::step: the estimate at t = {} lies inside no region", state.t));
  if (static_cast<std::size_t>(mode) != state.mode) {
    state.mode = static_cast<std::size_t>(mode);
    ++state.mode_switches;
  }
}

int SampledPwlObserver::mode_of_estimate(ConstVectorRef x) {
  const std::vector<PwlBoundary>& boundaries = plant_.boundaries;
  for (std::size_t b = 0; b < boundaries.size(); ++b) side_[b] = boundaries[b].H.dot(x);
  for (int j = 0; j < plant_.mode_count(); ++j) {
    bool inside = true;
    for (std::size_t b = 0; b < boundaries.size() && inside; ++b) {
      if (boundaries[b].mode_a == j && !(side_[b] <= 0.0)) inside = false;
      if (boundaries[b].mode_b == j && !(side_[b] > 0.0)) inside = false;
    }
    if (inside) return j;
  }
  return -1;
}

}  // namespace hysim
