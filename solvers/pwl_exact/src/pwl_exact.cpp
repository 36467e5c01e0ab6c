#include "hysim/solvers/pwl_exact.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <unsupported/Eigen/MatrixFunctions>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kLeafWidth = 1.0 / 64.0;  // a bracket is at most this part of a step
constexpr int kMaxDepth = 40;              // 2^-40 of a step: narrower double roots are tangencies

// A polynomial p(sigma) = sum c[k] sigma^k, k < size, and the side f = side * p that means "out".
struct GuardPolynomial {
  const double* c;
  int size;
  double side;
  double* scratch;  // size entries, for Taylor shifts

  double value(double x) const {
    double v = c[size - 1];
    for (int k = size - 2; k >= 0; --k) v = v * x + c[k];
    return side * v;
  }
  void value_and_slope(double x, double& v, double& dv) const {
    v = c[size - 1];
    dv = 0.0;
    for (int k = size - 2; k >= 0; --k) {
      dv = dv * x + v;
      v = v * x + c[k];
    }
    v *= side;
    dv *= side;
  }
  // True when f < 0 on all of [a, b], proven by the Taylor expansion at the midpoint.
  bool stays_inside(double a, double b) const {
    const double m = 0.5 * (a + b), r = 0.5 * (b - a);
    for (int k = 0; k < size; ++k) scratch[k] = c[k];
    for (int i = 0; i < size - 1; ++i)
      for (int k = size - 2; k >= i; --k) scratch[k] += m * scratch[k + 1];
    double bound = 0.0, rk = 1.0;
    for (int k = 1; k < size; ++k) {
      rk *= r;
      bound += std::abs(scratch[k]) * rk;
    }
    return side * scratch[0] + bound < 0.0;
  }
  // The first sub-interval of [a, b] (f(a) <= 0) whose end is outside, or nothing.
  std::optional<std::pair<double, double>> first_exit(double a, double b, int depth, long& searched) const {
    ++searched;
    if (stays_inside(a, b)) return std::nullopt;
    const double fb = value(b);
    if (fb > 0.0 && (b - a <= kLeafWidth || depth >= kMaxDepth)) return std::pair{a, b};
    if (depth >= kMaxDepth) return std::nullopt;  // a tangency: touches zero, does not cross
    const double m = 0.5 * (a + b);
    if (auto left = first_exit(a, m, depth + 1, searched)) return left;
    return first_exit(m, b, depth + 1, searched);
  }
  // Safeguarded Newton in [a, b] with f(a) <= 0 < f(b).
  double refine(double a, double b, long& iterations) const {
    double x = 0.5 * (a + b), previous_width = b - a;
    for (int it = 0; it < 200; ++it) {
      ++iterations;
      double f, df;
      value_and_slope(x, f, df);
      if (f > 0.0) b = x;
      else a = x;
      if (f == 0.0 || b - a <= 4.0 * kEps * std::max(1.0, b)) return x;
      double next = df != 0.0 ? x - f / df : a - 1.0;
      const double width = b - a;
      if (!(next > a && next < b) || width > 0.5 * previous_width) next = 0.5 * (a + b);
      previous_width = width;
      if (std::abs(next - x) <= 2.0 * kEps * std::max(1.0, std::abs(x))) return next;
      x = next;
    }
    return 0.5 * (a + b);
  }
};

}  // namespace

std::string ExactPwlOptions::validate() const {
  std::string problems;
  auto add = [&](const std::string& p) { problems += (problems.empty() ? "" : "\n") + p; };
  if (!std::isfinite(t_end)) add("t_end must be finite");
  if (!(step_fraction > 0.0 && step_fraction <= 0.25)) add(fmt::format("step_fraction = {} must be in (0, 1/4]", step_fraction));
  if (taylor_degree < 8 || taylor_degree > 40) add(fmt::format("taylor_degree = {} must be in 8..40", taylor_degree));
  if (!(output_interval >= 0.0) || !std::isfinite(output_interval)) add("output_interval must be finite and >= 0");
  if (max_jumps < 0) add("max_jumps must be >= 0");
  return problems;
}

std::string ExactPwlSummary::brief_report() const {
  return fmt::format("exact PWL: {} at t = {:.6g} after {} steps ({} searched), {} jumps, {} Newton iterations, {:.3g} ms{}",
                     to_string(termination), t_final, steps, searched_steps, jumps, newton_iterations, 1e3 * wall_time_s,
                     message.empty() ? "" : " - " + message);
}

ExactPwlSimulator::ExactPwlSimulator(SignSwitchedLinearSystem system, SinusoidalInput input, ExactPwlOptions options)
    : system_(std::move(system)), input_(input), options_(std::move(options)) {
  system_.validate();
  if (const std::string problems = options_.validate(); !problems.empty())
    throw ArgumentError("ExactPwlOptions: " + problems);
  if (!std::isfinite(input_.amplitude) || !std::isfinite(input_.angular_frequency) || input_.angular_frequency < 0.0)
    throw ArgumentError(fmt::format("SinusoidalInput: amplitude {} and angular frequency {} must be finite, the frequency >= 0",
                                    input_.amplitude, input_.angular_frequency));
  n_ = system_.state_dim();
  const int N = n_ + 2, d = options_.taylor_degree;
  const double omega = input_.angular_frequency;
  const std::size_t k = system_.planes.size();
  for (std::size_t q = 0; q < system_.A.size(); ++q) {
    Matrix A = Matrix::Zero(N, N);
    A.topLeftCorner(n_, n_) = system_.A[q];
    A.block(0, n_, n_, 1) = system_.b;
    A(n_, n_ + 1) = omega;
    A(n_ + 1, n_) = -omega;
    const double rho = std::max(omega, system_.A[q].eigenvalues().cwiseAbs().maxCoeff());
    const double h = rho > 0.0 ? options_.step_fraction * 2.0 * std::numbers::pi / rho : std::max(1.0, std::abs(options_.t_end));
    const Matrix Ah = A * h;
    E_.push_back(Ah.exp());
    Matrix R(static_cast<Eigen::Index>(k) * (d + 1), N);
    for (std::size_t i = 0; i < k; ++i) {
      const Eigen::Index r0 = static_cast<Eigen::Index>(i) * (d + 1);
      R.row(r0).setZero();
      R.row(r0).head(n_) = system_.planes[i].transpose();
      for (int j = 1; j <= d; ++j) R.row(r0 + j) = R.row(r0 + j - 1) * Ah / static_cast<double>(j);
    }
    if (!E_.back().allFinite() || !R.allFinite())
      throw ModelError(fmt::format("ExactPwlSimulator: the exponential of mode '{}' is not finite", system_.mode_names[q]));
    R_.push_back(std::move(R));
    A_aug_.push_back(std::move(A));
    steps_.push_back(h);
  }
  z_.resize(N);
  z_next_.resize(N);
  term_.resize(N);
  term_next_.resize(N);
  coeffs_.resize(d + 1);
  shifted_.resize(d + 1);
}

void ExactPwlSimulator::propagate_series(int q, double tau, const Vector& z, Vector& out) {
  out = z;
  term_ = z;
  const double scale = z.cwiseAbs().maxCoeff();
  for (int j = 1; j <= options_.taylor_degree; ++j) {
    term_next_.noalias() = A_aug_[static_cast<std::size_t>(q)] * term_;
    term_next_ *= tau / static_cast<double>(j);
    out += term_next_;
    term_.swap(term_next_);
    if (term_.cwiseAbs().maxCoeff() <= 1e-18 * scale) break;
  }
}

int ExactPwlSimulator::leaving_side(int q, std::size_t i, bool& on_plane) {
  const int d = options_.taylor_degree;
  coeffs_.noalias() = R_[static_cast<std::size_t>(q)].middleRows(static_cast<Eigen::Index>(i) * (d + 1), d + 1) * z_;
  // The rounding levels of the search loop in run(): of g itself, and of its higher coefficients.
  const double band =
      64.0 * kEps * (system_.planes[i].lpNorm<1>() * z_.head(n_).lpNorm<Eigen::Infinity>() + coeffs_.lpNorm<1>());
  on_plane = std::abs(coeffs_[0]) <= band;
  if (!on_plane) return coeffs_[0] > 0.0 ? 1 : -1;
  const double big = coeffs_.cwiseAbs().maxCoeff();
  for (int m = 1; m <= d; ++m)
    if (std::abs(coeffs_[m]) > 64.0 * kEps * big) return coeffs_[m] > 0.0 ? 1 : -1;
  return 0;
}

int ExactPwlSimulator::start_mode() {
  const std::size_t k = system_.planes.size();
  int q = 0;
  for (std::size_t i = 0; i < k; ++i)
    if (system_.planes[i].dot(z_.head(n_)) > 0.0) q |= 1 << (k - 1 - i);
  for (std::size_t i = 0; i < k; ++i) {
    const int bit = 1 << (k - 1 - i);
    bool on_plane = false;
    const int below = leaving_side(q & ~bit, i, on_plane);
    if (!on_plane) continue;  // the sign of H_i^T x0 decided it
    // On plane i (within rounding): the side the flow moves into. Each side's own flow must stay
    // on its side, as HybridAutomaton::initial_mode admits a mode; for a field continuous across
    // the plane both give the same first significant coefficient.
    const int above = leaving_side(q | bit, i, on_plane);
    const bool below_ok = below <= 0, above_ok = above >= 0;
    if (below == 0 && above == 0) {
      q &= ~bit;  // at rest on the plane in both modes: the side H^T x <= 0, as off it
    } else if (below_ok && !above_ok) {
      q &= ~bit;
    } else if (above_ok && !below_ok) {
      q |= bit;
    } else if (below_ok && above_ok) {
      throw ArgumentError(fmt::format(
          "ExactPwlSimulator::run: x0 lies on plane {} ('{}' / '{}') and the flows on both sides move away from it, so "
          "either side could be the start; move x0 off the plane",
          i, system_.rising_labels[i], system_.falling_labels[i]));
    } else {
      throw ArgumentError(fmt::format(
          "ExactPwlSimulator::run: x0 lies on plane {} ('{}' / '{}') and the flow on each side moves into the other: "
          "the solution slides along the plane, which this solver does not represent",
          i, system_.rising_labels[i], system_.falling_labels[i]));
    }
  }
  return q;
}

ExactPwlSummary ExactPwlSimulator::run(double t0, const Vector& x0, HybridArc& arc) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (x0.size() != n_ || !x0.allFinite())
    throw ArgumentError(fmt::format("ExactPwlSimulator::run: x0 must have {} finite entries, got {}", n_, x0.size()));
  if (!std::isfinite(t0) || t0 > options_.t_end)
    throw ArgumentError(fmt::format("ExactPwlSimulator::run: t0 = {} must be finite and <= t_end = {}", t0, options_.t_end));
  if (arc.empty() || arc.mode_names() != system_.mode_names || arc.state_dim() != n_) arc = HybridArc(system_.mode_names, n_);
  const std::size_t k = system_.planes.size();
  std::vector<std::size_t> rising(k), falling(k);  // set-up, before the loop
  for (std::size_t i = 0; i < k; ++i) {
    rising[i] = arc.add_label(system_.rising_labels[i]);
    falling[i] = arc.add_label(system_.falling_labels[i]);
  }
  const int d = options_.taylor_degree;
  const double u0 = input_.amplitude, omega = input_.angular_frequency;
  auto set_exosystem = [&](double t, Vector& z) {
    z[n_] = u0 * std::sin(omega * t);
    z[n_ + 1] = u0 * std::cos(omega * t);
  };

  ExactPwlSummary summary;
  summary.message.clear();
  double t = t0;
  int j = 0;
  z_.head(n_) = x0;
  set_exosystem(t, z_);
  int q = start_mode();
  arc.add_sample(t, j, q, z_.head(n_));
  double next_output = options_.output_interval > 0.0 ? t0 + options_.output_interval : std::numeric_limits<double>::infinity();
  long output_count = 1;
  auto write_outputs_until = [&](double t_stop, bool inclusive) {  // samples in (t, t_stop) or (t, t_stop]
    while (next_output < t_stop || (inclusive && next_output == t_stop)) {
      propagate_series(q, next_output - t, z_, z_next_);
      arc.add_sample(next_output, j, q, z_next_.head(n_));
      next_output = t0 + static_cast<double>(++output_count) * options_.output_interval;
    }
  };

  summary.termination = Termination::reached_end_time;
  double last_jump_time = std::numeric_limits<double>::quiet_NaN();
  int same_time_jumps = 0;
  while (t < options_.t_end) {
    if (summary.jumps >= options_.max_jumps) {
      summary.termination = Termination::jump_limit;
      summary.message = fmt::format("max_jumps = {} reached", options_.max_jumps);
      break;
    }
    const std::size_t qs = static_cast<std::size_t>(q);
    const double h = steps_[qs];
    const double sigma_end = std::min(1.0, (options_.t_end - t) / h);
    // The earliest exit over all planes within [0, sigma_end].
    double best_sigma = std::numeric_limits<double>::infinity();
    std::size_t best_plane = k;
    for (std::size_t i = 0; i < k; ++i) {
      coeffs_.noalias() = R_[qs].middleRows(static_cast<Eigen::Index>(i) * (d + 1), d + 1) * z_;
      const bool above = (q >> (k - 1 - i)) & 1;
      const double side = above ? -1.0 : 1.0;
      // The rounding level of g at a switch: the state there is known to about eps |x|.
      const double band =
          64.0 * kEps * (system_.planes[i].lpNorm<1>() * z_.head(n_).lpNorm<Eigen::Infinity>() + coeffs_.lpNorm<1>());
      int first = 0;  // leading coefficient of the polynomial searched
      if (side * coeffs_[0] > band) {  // already outside: a crossing rounded past the last step end
        best_sigma = 0.0;
        best_plane = i;
        continue;
      }
      if (std::abs(coeffs_[0]) <= band) {  // on the plane: which way does it leave?
        const double big = coeffs_.cwiseAbs().maxCoeff();
        first = 1;
        while (first <= d && std::abs(coeffs_[first]) <= 64.0 * kEps * big) ++first;
        if (first > d) continue;  // at rest on the plane
        if (side * coeffs_[first] > 0.0) {
          best_sigma = 0.0;
          best_plane = i;
          continue;
        }
      }
      const GuardPolynomial p{coeffs_.data() + first, d + 1 - first, side, shifted_.data()};
      double reach = side * coeffs_[first], se = 1.0;  // whole-step exclusion from sigma = 0
      for (int m = first + 1; m <= d; ++m) reach += std::abs(coeffs_[m]) * (se *= sigma_end);
      if (reach < 0.0) continue;
      ++summary.searched_steps;
      long searched = 0;
      const auto bracket = p.first_exit(0.0, sigma_end, 0, searched);
      if (!bracket || bracket->first >= best_sigma) continue;
      const double sigma = p.refine(bracket->first, bracket->second, summary.newton_iterations);
      if (sigma < best_sigma) {
        best_sigma = sigma;
        best_plane = i;
      }
    }

    if (best_plane < k) {
      const double tau = best_sigma * h;
      write_outputs_until(t + tau, false);
      if (tau > 0.0) propagate_series(q, tau, z_, z_next_), z_.swap(z_next_);
      t += tau;
      set_exosystem(t, z_);
      const int bit = 1 << (k - 1 - best_plane);
      const int target = q ^ bit;
      const std::size_t label = (target & bit) ? rising[best_plane] : falling[best_plane];
      arc.add_sample(t, j, q, z_.head(n_));
      arc.add_event(t, j, q, target, label, z_.head(n_), z_.head(n_));
      ++j;
      arc.add_sample(t, j, target, z_.head(n_));
      q = target;
      ++summary.jumps;
      same_time_jumps = (t == last_jump_time) ? same_time_jumps + 1 : 0;
      last_jump_time = t;
      if (same_time_jumps >= 30) {
        summary.termination = Termination::zeno;
        summary.message = fmt::format("30 switches at t = {} without time advancing (sliding on a plane?)", t);
        break;
      }
      continue;
    }
    if (sigma_end < 1.0) {
      write_outputs_until(options_.t_end, false);
      propagate_series(q, options_.t_end - t, z_, z_next_);
      z_.swap(z_next_);
      t = options_.t_end;
    } else {
      write_outputs_until(t + h, true);
      z_next_.noalias() = E_[qs] * z_;
      z_.swap(z_next_);
      t += h;
    }
    set_exosystem(t, z_);
    ++summary.steps;
    if (!z_.allFinite()) {
      summary.termination = Termination::non_finite_state;
      summary.message = fmt::format("the state is not finite at t = {}", t);
      break;
    }
  }
  if (arc.time(arc.size() - 1) < t || arc.size() == 1) arc.add_sample(t, j, q, z_.head(n_));
  summary.t_final = t;
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

ExactPwlSummary simulate_pwl_exact(const PwlSystem& system, const SinusoidalInput& input, double t0, const Vector& x0,
                                   const ExactPwlOptions& options, HybridArc& arc) {
  ExactPwlSimulator simulator(SignSwitchedLinearSystem::from(system), input, options);
  return simulator.run(t0, x0, arc);
}

}  // namespace hysim
