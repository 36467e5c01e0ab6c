#include "hysim/core/set_valued/stick_slip_automaton.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// Everything the flows and guards need, shared by their closures. u is the context's input, as
// every flow and guard receives it.
struct StickSlipData {
  Matrix A, B, G;
  Eigen::RowVectorXd H, D;  // D empty: no feedthrough
  Eigen::RowVectorXd HA, HB;  // H A and H B, so that lambda_req needs no temporary
  double HG = 0.0;
  double s = 0.0, lo = 0.0, hi = 0.0;
  Matrix stick_projector;  // I - G H / (H G): removes the part of xdot that would change v
  std::shared_ptr<const ScalarSetValuedMap> rho;
  int m = 0;

  double v(ConstVectorRef x, ConstVectorRef u) const {
    double value = H.dot(x);
    if (D.size() != 0) value += D.dot(u);
    return value;
  }
  double required_multiplier(ConstVectorRef x, ConstVectorRef u) const {
    double Hxdot = HA.dot(x);
    if (m > 0) Hxdot += HB.dot(u);
    return Hxdot / HG;
  }
  // lazyProduct: for a few states Eigen's general matrix-vector kernel costs more than the sums.
  void linear_part(ConstVectorRef x, ConstVectorRef u, VectorRef xdot) const {
    xdot.noalias() = A.lazyProduct(x);
    if (m > 0) xdot.noalias() += B.lazyProduct(u);
  }
  // J -= slope G H, column by column: an outer-product expression would need a temporary.
  void subtract_branch_slope(double slope, MatrixRef J) const {
    for (Eigen::Index j = 0; j < J.cols(); ++j) J.col(j) -= (slope * H[j]) * G.col(0);
  }
  // The branch above s, continued by its limit hi at and below s (and symmetrically for slip-):
  // continuous, so the guard crossing slightly beyond s is located smoothly.
  double upper_branch(double v_) const { return v_ > s ? rho->value(v_).lower : hi; }
  double lower_branch(double v_) const { return v_ < s ? rho->value(v_).lower : lo; }
};

}  // namespace

HybridAutomaton make_stick_slip_automaton(const LureSystem& system, std::shared_ptr<const ScalarSetValuedMap> rho,
                                          StickSlipInput input) {
  system.validate();
  if (!rho) throw ModelError("make_stick_slip_automaton: rho is a null pointer");
  if (system.multiplier_dim() != 1)
    throw ModelError(fmt::format("make_stick_slip_automaton: needs a scalar map (l = 1), the system has l = {}",
                                 system.multiplier_dim()));
  const auto points = rho->set_valued_points();
  if (points.size() != 1)
    throw ModelError(fmt::format("make_stick_slip_automaton: {} has {} set-valued points; a stick/slip automaton needs exactly one",
                                 rho->describe(), points.size()));
  auto data = std::make_shared<StickSlipData>();
  data->A = system.A;
  data->B = system.B;
  data->G = system.G;
  data->H = system.H.row(0);
  data->HA = data->H * system.A;
  data->HB = data->H * system.B;
  if (system.D.size() != 0) data->D = system.D.row(0);
  data->m = system.input_dim();
  data->HG = (system.H * system.G)(0, 0);
  data->s = points[0];
  const Interval set = rho->value(points[0]);
  if (!std::isfinite(set.lower) || !std::isfinite(set.upper))
    throw ModelError(fmt::format("make_stick_slip_automaton: rho({}) = [{}, {}] is unbounded; stick needs a bounded set",
                                 points[0], set.lower, set.upper));
  data->lo = set.lower;
  data->hi = set.upper;
  if (!(data->HG > 0.0))
    throw ModelError(fmt::format(
        "make_stick_slip_automaton: H G = {} must be > 0 (the multiplier must slow v down for stick to exist)", data->HG));
  const int n = system.state_dim();
  data->stick_projector = Matrix::Identity(n, n) - system.G * system.H / data->HG;
  data->rho = std::move(rho);
  if (data->D.size() != 0 && data->D.lpNorm<Eigen::Infinity>() != 0.0 && input != StickSlipInput::constant)
    throw ModelError(fmt::format(
        "make_stick_slip_automaton: the system has a feedthrough D = [{}] in v = H x + D u; with a time-varying "
        "input lambda_req would miss d(D u)/dt, which is not supported. Pass StickSlipInput::constant if u is "
        "constant, or move u into the state",
        fmt::join(data->D.data(), data->D.data() + data->D.size(), ", ")));

  HybridAutomaton::Builder builder(n, data->m);
  auto d = std::shared_ptr<const StickSlipData>(data);

  builder.add_mode({.name = "slip+",
                    .flow = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef xdot) {
                      d->linear_part(x, u, xdot);
                      xdot -= d->G.col(0) * d->upper_branch(d->v(x, u));
                    },
                    .jacobian = [d](double, ConstVectorRef x, ConstVectorRef u, MatrixRef J) {
                      const double v = d->v(x, u);
                      J = d->A;
                      if (v > d->s) d->subtract_branch_slope(d->rho->branch_slope(v), J);
                    },
                    .invariant = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef c) { c[0] = d->v(x, u) - d->s; },
                    .invariant_dim = 1});
  builder.add_mode({.name = "stick",
                    .flow = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef xdot) {
                      thread_local Vector free;
                      free.resize(x.size());
                      d->linear_part(x, u, free);
                      xdot.noalias() = d->stick_projector.lazyProduct(free);
                    },
                    .jacobian = [d](double, ConstVectorRef, ConstVectorRef, MatrixRef J) {
                      J.noalias() = d->stick_projector * d->A;
                    },
                    // v = s, and the multiplier that holds it inside rho(s) = [lo, hi]
                    .invariant = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef c) {
                      const double v = d->v(x, u), lambda = d->required_multiplier(x, u);
                      c[0] = v - d->s;
                      c[1] = d->s - v;
                      c[2] = d->hi - lambda;
                      c[3] = lambda - d->lo;
                    },
                    .invariant_dim = 4});
  builder.add_mode({.name = "slip-",
                    .flow = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef xdot) {
                      d->linear_part(x, u, xdot);
                      xdot -= d->G.col(0) * d->lower_branch(d->v(x, u));
                    },
                    .jacobian = [d](double, ConstVectorRef x, ConstVectorRef u, MatrixRef J) {
                      const double v = d->v(x, u);
                      J = d->A;
                      if (v < d->s) d->subtract_branch_slope(d->rho->branch_slope(v), J);
                    },
                    .invariant = [d](double, ConstVectorRef x, ConstVectorRef u, VectorRef c) { c[0] = d->s - d->v(x, u); },
                    .invariant_dim = 1});

  const ResetMap project_onto_stick = [d](double, ConstVectorRef x_minus, ConstVectorRef u, VectorRef x_plus) {
    x_plus = x_minus - d->G.col(0) * ((d->v(x_minus, u) - d->s) / d->HG);
  };
  auto guard = [d](auto g_of) {
    return [d, g_of](double, ConstVectorRef x, ConstVectorRef u, VectorRef g) {
      g[0] = g_of(d->v(x, u) - d->s, d->required_multiplier(x, u));
    };
  };
  const double lo = d->lo, hi = d->hi;
  builder.add_transition({.name = "slip+->stick", .from = "slip+", .to = "stick",
                          .guard = guard([lo](double dv, double lambda) { return std::max(dv, lo - lambda); }),
                          .direction = CrossingDirection::falling, .reset = project_onto_stick});
  builder.add_transition({.name = "slip+->slip-", .from = "slip+", .to = "slip-",
                          .guard = guard([lo](double dv, double lambda) { return std::max(dv, lambda - lo); }),
                          .direction = CrossingDirection::falling});
  builder.add_transition({.name = "slip-->stick", .from = "slip-", .to = "stick",
                          .guard = guard([hi](double dv, double lambda) { return std::max(-dv, lambda - hi); }),
                          .direction = CrossingDirection::falling, .reset = project_onto_stick});
  builder.add_transition({.name = "slip-->slip+", .from = "slip-", .to = "slip+",
                          .guard = guard([hi](double dv, double lambda) { return std::max(-dv, hi - lambda); }),
                          .direction = CrossingDirection::falling});
  builder.add_transition({.name = "stick->slip+", .from = "stick", .to = "slip+",
                          .guard = guard([hi](double, double lambda) { return lambda - hi; }),
                          .direction = CrossingDirection::rising});
  builder.add_transition({.name = "stick->slip-", .from = "stick", .to = "slip-",
                          .guard = guard([lo](double, double lambda) { return lambda - lo; }),
                          .direction = CrossingDirection::falling});
  if (system.output_dim() > 0) {
    builder.set_output(system.output_dim(), [C = system.C](double, ConstVectorRef x, ConstVectorRef, VectorRef y) {
      y.noalias() = C * x;
    });
  }
  return builder.build();
}

}  // namespace hysim
