#include "hysim/core/set_valued/stick_slip_automaton.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// Everything the flows and guards need, shared by their closures.
struct StickSlipData {
  Matrix A, B, G;
  Eigen::RowVectorXd H, D;  // D empty: no feedthrough
  Eigen::RowVectorXd HA, HB;  // H A and H B, so that lambda_req needs no temporary
  double HG = 0.0;
  double s = 0.0, lo = 0.0, hi = 0.0;
  Matrix stick_projector;  // I - G H / (H G): removes the part of xdot that would change v
  std::shared_ptr<const ScalarSetValuedMap> rho;
  InputSignal input;
  int m = 0;

  // u(t) into a per-thread buffer, so flows and guards do not allocate once it has its size.
  const Vector& u(double t) const {
    thread_local Vector buffer;
    buffer.resize(m);
    if (input && m > 0) {
      input(t, buffer);
    } else {
      buffer.setZero();
    }
    return buffer;
  }
  double v(double t, ConstVectorRef x) const {
    double value = H.dot(x);
    if (D.size() != 0) value += D.dot(u(t));
    return value;
  }
  double required_multiplier(double t, ConstVectorRef x) const {
    double Hxdot = HA.dot(x);
    if (m > 0) Hxdot += HB.dot(u(t));
    return Hxdot / HG;
  }
  void linear_part(double t, ConstVectorRef x, VectorRef xdot) const {
    xdot.noalias() = A * x;
    if (m > 0) xdot.noalias() += B * u(t);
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
                                          InputSignal input) {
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
  data->input = std::move(input);

  HybridAutomaton::Builder builder(n);
  auto d = std::shared_ptr<const StickSlipData>(data);

  builder.add_mode({.name = "slip+",
                    .flow = [d](double t, ConstVectorRef x, ConstVectorRef, VectorRef xdot) {
                      d->linear_part(t, x, xdot);
                      xdot -= d->G.col(0) * d->upper_branch(d->v(t, x));
                    },
                    .jacobian = [d](double t, ConstVectorRef x, ConstVectorRef, MatrixRef J) {
                      const double v = d->v(t, x);
                      J = d->A;
                      if (v > d->s) d->subtract_branch_slope(d->rho->branch_slope(v), J);
                    }});
  builder.add_mode({.name = "stick",
                    .flow = [d](double t, ConstVectorRef x, ConstVectorRef, VectorRef xdot) {
                      thread_local Vector free;
                      free.resize(x.size());
                      d->linear_part(t, x, free);
                      xdot.noalias() = d->stick_projector * free;
                    },
                    .jacobian = [d](double, ConstVectorRef, ConstVectorRef, MatrixRef J) {
                      J.noalias() = d->stick_projector * d->A;
                    }});
  builder.add_mode({.name = "slip-",
                    .flow = [d](double t, ConstVectorRef x, ConstVectorRef, VectorRef xdot) {
                      d->linear_part(t, x, xdot);
                      xdot -= d->G.col(0) * d->lower_branch(d->v(t, x));
                    },
                    .jacobian = [d](double t, ConstVectorRef x, ConstVectorRef, MatrixRef J) {
                      const double v = d->v(t, x);
                      J = d->A;
                      if (v < d->s) d->subtract_branch_slope(d->rho->branch_slope(v), J);
                    }});

  const ResetMap project_onto_stick = [d](double t, ConstVectorRef x_minus, ConstVectorRef, VectorRef x_plus) {
    x_plus = x_minus - d->G.col(0) * ((d->v(t, x_minus) - d->s) / d->HG);
  };
  auto lambda = [d](double t, ConstVectorRef x) { return d->required_multiplier(t, x); };

  builder.add_transition({.name = "slip+->stick", .from = "slip+", .to = "stick",
                          .guard = [d, lambda](double t, ConstVectorRef x, ConstVectorRef, VectorRef g) {
                            g[0] = std::max(d->v(t, x) - d->s, d->lo - lambda(t, x));
                          },
                          .direction = CrossingDirection::falling, .reset = project_onto_stick});
  builder.add_transition({.name = "slip+->slip-", .from = "slip+", .to = "slip-",
                          .guard = [d, lambda](double t, ConstVectorRef x, ConstVectorRef, VectorRef g) {
                            g[0] = std::max(d->v(t, x) - d->s, lambda(t, x) - d->lo);
                          },
                          .direction = CrossingDirection::falling});
  builder.add_transition({.name = "slip-->stick", .from = "slip-", .to = "stick",
                          .guard = [d, lambda](double t, ConstVectorRef x, ConstVectorRef, VectorRef g) {
                            g[0] = std::max(d->s - d->v(t, x), lambda(t, x) - d->hi);
                          },
                          .direction = CrossingDirection::falling, .reset = project_onto_stick});
  builder.add_transition({.name = "slip-->slip+", .from = "slip-", .to = "slip+",
                          .guard = [d, lambda](double t, ConstVectorRef x, ConstVectorRef, VectorRef g) {
                            g[0] = std::max(d->s - d->v(t, x), d->hi - lambda(t, x));
                          },
                          .direction = CrossingDirection::falling});
  builder.add_transition({.name = "stick->slip+", .from = "stick", .to = "slip+",
                          .guard = [lambda, d](double t, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = lambda(t, x) - d->hi; },
                          .direction = CrossingDirection::rising});
  builder.add_transition({.name = "stick->slip-", .from = "stick", .to = "slip-",
                          .guard = [lambda, d](double t, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = lambda(t, x) - d->lo; },
                          .direction = CrossingDirection::falling});
  if (system.output_dim() > 0) {
    builder.set_output(system.output_dim(), [C = system.C](double, ConstVectorRef x, ConstVectorRef, VectorRef y) {
      y.noalias() = C * x;
    });
  }
  return builder.build();
}

std::string stick_slip_initial_mode(const LureSystem& system, const ScalarSetValuedMap& rho, const Vector& x0,
                                    const Vector& u0, double tolerance) {
  system.validate();
  const auto points = rho.set_valued_points();
  if (points.size() != 1)
    throw ModelError(fmt::format("stick_slip_initial_mode: {} must have exactly one set-valued point", rho.describe()));
  if (x0.size() != system.state_dim() || u0.size() != system.input_dim())
    throw ArgumentError(fmt::format("stick_slip_initial_mode: x0 has {} entries (need {}), u0 has {} (need {})", x0.size(),
                                    system.state_dim(), u0.size(), system.input_dim()));
  double v = (system.H * x0)(0);
  if (system.D.size() != 0) v += (system.D * u0)(0);
  const double s = points[0];
  if (v > s + tolerance) return "slip+";
  if (v < s - tolerance) return "slip-";
  Vector xdot = system.A * x0;
  if (system.input_dim() > 0) xdot += system.B * u0;
  const double lambda = (system.H * xdot)(0) / (system.H * system.G)(0, 0);
  const Interval set = rho.value(s);
  if (lambda > set.upper) return "slip+";
  if (lambda < set.lower) return "slip-";
  return "stick";
}

}  // namespace hysim
