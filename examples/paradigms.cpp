// Example (d): one system run in every paradigm that applies, and the runs compared.
//
// A mass on a spring whose far end is shaken, x_b(t) = a sin(omega t), sliding on a surface with
// direction-dependent dry friction (a ratchet-like texture: friction Fp when moving forward, Fm
// when moving back, anything in [-Fm, Fp] when stuck). As a Lur'e inclusion, x = (p, v):
//
//   m v' in -k (p - x_b(t)) - c v - rho(v),   rho(v) = Fp for v > 0, -Fm for v < 0, [-Fm, Fp] at 0
//   xdot in A x + B u(t) - G rho(H x),  u = x_b,  A = [0 1; -k/m -c/m],  B = [0; k/m],  G = [0; 1/m],  H = [0 1]
//
// The one description (LureSystem + map) is run three ways:
//   1. event-driven, the stick/slip automaton (make_stick_slip_automaton) on CVODE: the reference;
//   2. event-driven, the contact solver (ContactEventDriven), which composes the phases on the fly;
//   3. Moreau time-stepping (backward Euler, theta = 1) at four step sizes h.
// and compared with run_comparison.hpp: the state error on a time grid, the stick/slip events
// matched by label and time, and the observed order of the time-stepper.
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/lure_system.hpp"
#include "hysim/core/run_comparison.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

void print_events(const char* name, const HybridArc& arc) {
  fmt::print("{} ({} events):", name, arc.events().size());
  for (std::size_t e = 0; e < arc.events().size(); ++e)
    fmt::print("{}{:.3f} {}", e % 4 ? ", " : "\n  ", arc.event_time(e), arc.event_label(e));
  fmt::print("\n");
}

}  // namespace

int main() {
  const double m = 1.0, k = 4.0, c = 0.1, fp = 2.0, fm = 1.2;  // kg, N/m, N s/m, N, N
  const double a = 1.0, omega = 1.0;                           // m, rad/s
  const double t_end = 10.0;

  // One description for every paradigm.
  const LureInclusion oscillator{.system = {.A = (Matrix(2, 2) << 0, 1, -k / m, -c / m).finished(),
                                            .B = (Matrix(2, 1) << 0, k / m).finished(),
                                            .C = {},  // no output
                                            .G = (Matrix(2, 1) << 0, 1 / m).finished(),
                                            .H = (Matrix(1, 2) << 0, 1).finished()},
                                 .map = SignMap(-fm, fp)};
  const InputSignal base = [=](double t, VectorRef u) { u[0] = a * std::sin(omega * t); };
  const Vector x0 = Vector::Zero(2);
  std::vector<double> grid;
  for (int i = 1; i <= 20; ++i) grid.push_back(0.5 * i);

  // 1. The stick/slip automaton (modes slip+, stick, slip-), the reference.
  const HybridAutomaton automaton = make_stick_slip_automaton(oscillator);
  Context ctx = automaton.make_context(x0, 0.0, base, /*input_time_scale=*/1.0 / omega);
  EventDrivenOptions reference_options;
  reference_options.t_end = t_end;
  reference_options.rtol = 1e-10;
  reference_options.atol = 1e-12;
  reference_options.output_times = grid;
  HybridArc reference;
  const EventDrivenSummary s1 = simulate_event_driven(automaton, ctx, reference_options, reference);
  fmt::print("stick/slip automaton: {}\n", s1.brief_report());
  print_events("reference", reference);
  for (const StickInterval& s : stick_intervals(reference, oscillator.map.component(0)))
    fmt::print("  stuck [{:.3f}, {:.3f}] s\n", s.entry, s.exit);

  // 2. The contact solver, with the same options.
  ContactEventDriven contact_solver(oscillator, reference_options);
  ContactState contact_state = contact_solver.make_state(x0, 0.0, base, /*input_time_scale=*/1.0 / omega);
  HybridArc contact;
  const EventDrivenSummary s2 = contact_solver.run(contact_state, contact);
  const StateError contact_error = max_state_error(contact, reference, grid);
  const EventMatch contact_events = match_events(contact, reference, 1e-6);
  fmt::print("\ncontact solver: {}\n  vs reference: max state error {:.2e} on {} grid times; events {} of {} matched, "
             "largest time gap {:.2e} s\n",
             s2.brief_report(), contact_error.max, contact_error.compared, contact_events.pairs.size(),
             reference.events().size(), contact_events.max_gap);

  // 3. Moreau at four step sizes: state error on the grid, events matched, observed order.
  const std::vector<double> steps = {4e-3, 2e-3, 1e-3, 5e-4};
  std::vector<double> errors;
  bool moreau_events_ok = true, moreau_ok = true;
  fmt::print("\nMoreau (theta = 1) vs reference:\n{:>8} {:>7} {:>12} {:>9} {:>14}\n", "h", "steps", "state error",
             "events", "max gap");
  for (double h : steps) {
    MoreauOptions options;
    options.h = h;
    options.t_end = t_end;
    MoreauState state = make_moreau_state(oscillator, x0, 0.0, base);
    HybridArc arc;
    const MoreauSummary s = simulate_moreau(oscillator, state, options, arc);
    moreau_ok = moreau_ok && s.ok();
    const StateError error = max_state_error(arc, reference, grid, {.time_tolerance = 1e-6 * h});
    const EventMatch events = match_events(arc, reference, 20 * h);
    errors.push_back(error.max);
    moreau_events_ok = moreau_events_ok && events.complete() && events.same_sequence;
    fmt::print("{:8.0e} {:7} {:12.3e} {:>4}/{:<4} {:8.2e} = {:.1f} h\n", h, s.steps, error.max, events.pairs.size(),
               reference.events().size(), events.max_gap, events.max_gap / h);
  }
  const ObservedOrder order = observed_order(steps, errors);
  fmt::print("observed order {:.3f} (pairwise", order.fitted);
  for (double p : order.pairwise) fmt::print(" {:.2f}", p);
  fmt::print(")\n");

  // Checks: both event-driven runs agree to their tolerance; Moreau logs the same events (within
  // 20 h) at every h and converges at order 1.
  const bool event_driven_agree = s1.ok() && s2.ok() && contact_error.max < 1e-6 && contact_events.complete() &&
                                  contact_events.same_sequence;
  const bool stick_slip = reference.events().size() >= 4;
  const bool first_order = order.fitted > 0.8 && order.fitted < 1.2;
  if (!(event_driven_agree && stick_slip && moreau_ok && moreau_events_ok && first_order)) {
    fmt::print("paradigms: FAIL (event-driven agree {}, stick-slip {}, Moreau events {}, order {})\n", event_driven_agree,
               stick_slip, moreau_events_ok, first_order);
    return 1;
  }
  fmt::print("paradigms: PASS three paradigms agree; Moreau is first order ({:.2f})\n", order.fitted);
  return 0;
}
