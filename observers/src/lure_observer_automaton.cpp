#include "hysim/observers/lure_observer_automaton.hpp"

#include <fmt/format.h>

#include <memory>

#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/stick_slip_modes.hpp"

namespace hysim {
namespace {

// The observer's inclusion in xhat with input uy = (u, y, ydot): the linear part reads (u, y).
// For l = 1 with one set-valued point it is also the observer's parts of the stick/slip
// automaton (stick_slip_modes.hpp).
struct ObserverData {
  Matrix A, B, G, H, D;  // A - L C, [B L], G, H - K C, [D K] (B, D act on (u, y))
  Eigen::RowVectorXd K;  // l = 1 only: the row of K (acts on ydot)
  DiagonalMap rho;
  int m = 0, p = 0;
  double HG = 0.0;
  StickSlipPoint point;  // l = 1 with one set-valued point only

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
};

bool single_valued(const DiagonalMap& rho) {
  for (int i = 0; i < rho.dimension(); ++i)
    if (!rho.component(i).set_valued_points().empty()) return false;
  return true;
}

std::shared_ptr<const ObserverData> observer_data(const LureObserver& observer) {
  const LureSystem o = observer.observer_inclusion().system;
  auto d = std::make_shared<ObserverData>();
  d->A = o.A;
  d->B = o.B;
  d->G = o.G;
  d->H = o.H;
  d->D = o.D;
  d->rho = observer.plant().map;
  d->m = observer.plant().input_dim();
  d->p = observer.plant().output_dim();
  if (single_valued(d->rho)) return d;
  const char* advice = "use plant_and_observer() with the Moreau stepper, or SampledLureObserver";
  if (d->rho.dimension() != 1)
    throw ModelError(fmt::format("lure_observer_automaton: a set-valued map with l = {} components is not supported "
                                 "event-driven (only l = 1 or a single-valued map); {}",
                                 d->rho.dimension(), advice));
  d->point = stick_slip_point(d->rho.component_ptr(0), "lure_observer_automaton", advice);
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
  add_stick_slip_modes(builder, d);
  return builder.build();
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
  if (!plant.constant_input_reason().empty()) builder.require_constant_input(plant.constant_input_reason());
  const Matrix C = observer.plant().system.C;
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
