#include "hysim/observers/lure_observer_automaton.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// The observer's inclusion in xhat with input uy = (u, y, ydot): the linear part reads (u, y).
struct ObserverData {
  Matrix A, B, G, H, D;  // A - L C, [B L], G, H - K C, [D K] (B, D act on (u, y))
  Eigen::RowVectorXd K;  // l = 1 only: the row of K (acts on ydot)
  DiagonalMap rho;
  int m = 0, p = 0;
  double HG = 0.0, s = 0.0, lo = 0.0, hi = 0.0;

  auto uy(ConstVectorRef input) const { return input.head(m + p); }
  auto ydot(ConstVectorRef input) const { return input.tail(p); }
  double v(ConstVectorRef x, ConstVectorRef input) const { return H.row(0).dot(x) + D.row(0).dot(uy(input)); }
  void free_flow(ConstVectorRef x, ConstVectorRef input, VectorRef xdot) const {
    xdot.noalias() = A * x;
    xdot.noalias() += B * uy(input);
  }
  double required_multiplier(ConstVectorRef x, ConstVectorRef input) const {
    thread_local Vector free;
    free.resize(x.size());
    free_flow(x, input, free);
    return (H.row(0).dot(free) + K.dot(ydot(input))) / HG;
  }
  double upper_branch(double v_) const { return v_ > s ? rho.component(0).value(v_).lower : hi; }
  double lower_branch(double v_) const { return v_ < s ? rho.component(0).value(v_).lower : lo; }
};

bool single_valued(const DiagonalMap& rho) {
  for (int i = 0; i < rho.dimension(); ++i)
    if (!rho.component(i).set_valued_points().empty()) return false;
  return true;
}

std::shared_ptr<const ObserverData> observer_data(const LureObserver& observer) {
  const LureSystem o = observer.observer_system();
  auto d = std::make_shared<ObserverData>();
  d->A = o.A;
  d->B = o.B;
  d->G = o.G;
  d->H = o.H;
  d->D = o.D;
  d->rho = observer.map();
  d->m = observer.plant().input_dim();
  d->p = observer.plant().output_dim();
  if (single_valued(d->rho)) return d;
  const char* advice = "use plant_and_observer() with the Moreau stepper, or SampledLureObserver";
  if (d->rho.dimension() != 1)
    throw ModelError(fmt::format("lure_observer_automaton: a set-valued map with l = {} components is not supported "
                                 "event-driven (only l = 1 or a single-valued map); {}",
                                 d->rho.dimension(), advice));
  const auto points = d->rho.component(0).set_valued_points();
  if (points.size() != 1)
    throw ModelError(fmt::format("lure_observer_automaton: {} has {} set-valued points; only one is supported; {}",
                                 d->rho.component(0).describe(), points.size(), advice));
  const Interval set = d->rho.component(0).value(points[0]);
  if (!std::isfinite(set.lower) || !std::isfinite(set.upper))
    throw ModelError(fmt::format("lure_observer_automaton: rho({}) = [{}, {}] is unbounded; stick needs a bounded set; {}",
                                 points[0], set.lower, set.upper, advice));
  d->s = points[0];
  d->lo = set.lower;
  d->hi = set.upper;
  d->HG = (o.H * o.G)(0, 0);
  if (!(d->HG > 0.0))
    throw ModelError(fmt::format("lure_observer_automaton: (H - K C) G = {} must be > 0 (the multiplier must hold v_hat "
                                 "in stick; a certified observer has G^T P G > 0); {}",
                                 d->HG, advice));
  d->K = observer.K().row(0);
  return d;
}

}  // namespace

HybridAutomaton lure_observer_automaton(const LureObserver& observer) {
  const std::shared_ptr<const ObserverData> d = observer_data(observer);
  const int n = observer.state_dim();
  HybridAutomaton::Builder builder(n, d->m + 2 * d->p);
  builder.set_output(n, [](double, ConstVectorRef x, ConstVectorRef, VectorRef y) { y = x; });
  if (single_valued(d->rho)) {
    builder.add_mode({.name = "observer", .flow = [d](double, ConstVectorRef x, ConstVectorRef input, VectorRef xdot) {
                        thread_local Vector v, w;
                        v.resize(d->rho.dimension());
                        w.resize(d->rho.dimension());
                        v.noalias() = d->H * x;
                        v.noalias() += d->D * d->uy(input);
                        d->rho.selection(v, w);
                        d->free_flow(x, input, xdot);
                        xdot.noalias() -= d->G * w;
                      }});
    return builder.build();
  }
  builder.add_mode({.name = "slip+", .flow = [d](double, ConstVectorRef x, ConstVectorRef input, VectorRef xdot) {
                      d->free_flow(x, input, xdot);
                      xdot -= d->G.col(0) * d->upper_branch(d->v(x, input));
                    }});
  builder.add_mode({.name = "stick", .flow = [d](double, ConstVectorRef x, ConstVectorRef input, VectorRef xdot) {
                      const double w = d->required_multiplier(x, input);
                      d->free_flow(x, input, xdot);
                      xdot -= d->G.col(0) * w;
                    }});
  builder.add_mode({.name = "slip-", .flow = [d](double, ConstVectorRef x, ConstVectorRef input, VectorRef xdot) {
                      d->free_flow(x, input, xdot);
                      xdot -= d->G.col(0) * d->lower_branch(d->v(x, input));
                    }});
  const ResetMap onto_stick = [d](double, ConstVectorRef x, ConstVectorRef input, VectorRef x_plus) {
    x_plus = x - d->G.col(0) * ((d->v(x, input) - d->s) / d->HG);
  };
  auto guard = [d](auto g) {
    return [d, g](double, ConstVectorRef x, ConstVectorRef input, VectorRef out) { out[0] = g(*d, x, input); };
  };
  using D = ObserverData;
  builder.add_transition({.name = "slip+->stick", .from = "slip+", .to = "stick",
                          .guard = guard([](const D& d_, ConstVectorRef x, ConstVectorRef in) {
                            return std::max(d_.v(x, in) - d_.s, d_.lo - d_.required_multiplier(x, in));
                          }),
                          .direction = CrossingDirection::falling, .reset = onto_stick});
  builder.add_transition({.name = "slip+->slip-", .from = "slip+", .to = "slip-",
                          .guard = guard([](const D& d_, ConstVectorRef x, ConstVectorRef in) {
                            return std::max(d_.v(x, in) - d_.s, d_.required_multiplier(x, in) - d_.lo);
                          }),
                          .direction = CrossingDirection::falling});
  builder.add_transition({.name = "slip-->stick", .from = "slip-", .to = "stick",
                          .guard = guard([](const D& d_, ConstVectorRef x, ConstVectorRef in) {
                            return std::max(d_.s - d_.v(x, in), d_.required_multiplier(x, in) - d_.hi);
                          }),
                          .direction = CrossingDirection::falling, .reset = onto_stick});
  builder.add_transition({.name = "slip-->slip+", .from = "slip-", .to = "slip+",
                          .guard = guard([](const D& d_, ConstVectorRef x, ConstVectorRef in) {
                            return std::max(d_.s - d_.v(x, in), d_.hi - d_.required_multiplier(x, in));
                          }),
                          .direction = CrossingDirection::falling});
  builder.add_transition({.name = "stick->slip+", .from = "stick", .to = "slip+",
                          .guard = guard([](const D& d_, ConstVectorRef x, ConstVectorRef in) {
                            return d_.required_multiplier(x, in) - d_.hi;
                          }),
                          .direction = CrossingDirection::rising});
  builder.add_transition({.name = "stick->slip-", .from = "stick", .to = "slip-",
                          .guard = guard([](const D& d_, ConstVectorRef x, ConstVectorRef in) {
                            return d_.required_multiplier(x, in) - d_.lo;
                          }),
                          .direction = CrossingDirection::falling});
  return builder.build();
}

std::string lure_observer_initial_mode(const LureObserver& observer, const Vector& xhat0, const Vector& u0,
                                       const Vector& y0, const Vector& ydot0) {
  const std::shared_ptr<const ObserverData> d = observer_data(observer);
  if (xhat0.size() != observer.state_dim() || u0.size() != d->m || y0.size() != d->p || ydot0.size() != d->p)
    throw ArgumentError(fmt::format("lure_observer_initial_mode: xhat0, u0, y0, ydot0 have {}, {}, {}, {} entries; need {}, {}, {}, {}",
                                    xhat0.size(), u0.size(), y0.size(), ydot0.size(), observer.state_dim(), d->m, d->p, d->p));
  if (single_valued(d->rho)) return "observer";
  Vector input(d->m + 2 * d->p);
  input << u0, y0, ydot0;
  const double v = d->v(xhat0, input);
  if (v > d->s) return "slip+";
  if (v < d->s) return "slip-";
  const double w = d->required_multiplier(xhat0, input);
  if (w > d->hi) return "slip+";
  if (w < d->lo) return "slip-";
  return "stick";
}

CoupledAutomaton couple_lure_plant_and_observer(const HybridAutomaton& plant, const LureObserver& observer) {
  const int n = observer.state_dim(), m = observer.plant().input_dim(), p = observer.plant().output_dim();
  if (plant.state_dim() != n || plant.output_dim() != p)
    throw ModelError(fmt::format("couple_lure_plant_and_observer: the plant automaton has state {} and output {}, the "
                                 "observer needs n = {} and p = {}",
                                 plant.state_dim(), plant.output_dim(), n, p));
  // The plant with output (y, ydot): ydot = C f_q(t, x, u) from each mode's own flow.
  HybridAutomaton::Builder builder(n, plant.input_dim());
  builder.set_output(2 * p);
  const Matrix C = observer.plant().C;
  for (ModeId q = 0; q < plant.mode_count(); ++q) {
    Mode mode = plant.mode(q);
    mode.output = [C, flow = mode.flow](double t, ConstVectorRef x, ConstVectorRef u, VectorRef y) {
      thread_local Vector xdot;
      xdot.resize(x.size());
      flow(t, x, u, xdot);
      y.head(C.rows()).noalias() = C * x;
      y.tail(C.rows()).noalias() = C * xdot;
    };
    builder.add_mode(std::move(mode));
  }
  for (TransitionId k = 0; k < plant.transition_count(); ++k) builder.add_transition(plant.transition(k));
  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = builder.build()});
  parts.push_back({.name = "observer",
                   .automaton = lure_observer_automaton(observer),
                   .input = [m](double, ConstVectorRef u, const ComponentOutputs& outputs, VectorRef input) {
                     if (m > 0) input.head(m) = u;
                     input.tail(input.size() - m) = outputs[0];
                   }});
  return couple(std::move(parts), m);
}

}  // namespace hysim
