// Example (a): a hybrid model of your own, run event-driven.
//
// A water tank whose pump is switched by a level controller with hysteresis. The tank (area A)
// drains through a valve, q_out = a h; the pump delivers u(t) m^3/s (the input). The controller
// stops the pump when the level rises to h_high and starts it again when it falls to h_low. A
// second state, tau, is the time since the last switch: it is reset to 0 at every switch, so the
// state just before a switch holds the length of the phase that ends there.
//
//   pump_on  : A h' = u - a h,   tau' = 1,   invariant h <= h_high
//   pump_off : A h' = -a h,      tau' = 1,   invariant h >= h_low
//   stop_pump : pump_on -> pump_off when h rises through h_high,  tau+ = 0
//   start_pump: pump_off -> pump_on when h falls through h_low,   tau+ = 0
//
// Check: with a constant u the phases are exponentials, so every switching time is known in
// closed form (T = A / a, h_inf = u / a):
//   filling from h0 to h_high: T ln((h_inf - h0) / (h_inf - h_high)),
//   draining h_high -> h_low:  T ln(h_high / h_low),   filling h_low -> h_high: T ln((h_inf - h_low) / (h_inf - h_high)).
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "hysim/core/input.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

int main() {
  const double area = 2.0, valve = 0.5;  // A [m^2], a [m^2/s]
  const double h_low = 1.0, h_high = 2.0;
  const double pump_flow = 1.6;          // u [m^3/s]

  HybridAutomaton::Builder b(/*state_dim=*/2, /*input_dim=*/1);  // x = (h, tau), u = pump flow
  b.add_mode({.name = "pump_on",
              .flow = [=](double, ConstVectorRef x, ConstVectorRef u, VectorRef dx) {
                dx[0] = (u[0] - valve * x[0]) / area;
                dx[1] = 1.0;
              },
              .invariant = [=](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = h_high - x[0]; },
              .invariant_dim = 1});
  b.add_mode({.name = "pump_off",
              .flow = [=](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) {
                dx[0] = -valve * x[0] / area;
                dx[1] = 1.0;
              },
              .invariant = [=](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = x[0] - h_low; },
              .invariant_dim = 1});
  const auto restart_timer = [](double, ConstVectorRef xm, ConstVectorRef, VectorRef xp) {
    xp[0] = xm[0];
    xp[1] = 0.0;
  };
  b.add_transition({.name = "stop_pump", .from = "pump_on", .to = "pump_off",
                    .guard = [=](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - h_high; },
                    .direction = CrossingDirection::rising,
                    .reset = restart_timer});
  b.add_transition({.name = "start_pump", .from = "pump_off", .to = "pump_on",
                    .guard = [=](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - h_low; },
                    .direction = CrossingDirection::falling,
                    .reset = restart_timer});
  const HybridAutomaton tank = b.build();

  // The run starts in the mode its state says: h0 = 0.5 lies only in pump_on's invariant.
  const Vector x0 = (Vector(2) << 0.5, 0.0).finished();
  Context ctx = tank.make_context(x0, /*t0=*/0.0, constant_input(Vector::Constant(1, pump_flow)));

  EventDrivenOptions options;
  options.t_end = 20.0;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  HybridArc arc;
  const EventDrivenSummary summary = simulate_event_driven(tank, ctx, options, arc);
  fmt::print("{}\n", summary.brief_report());
  fmt::print("started in {}, ended in {} at h = {:.4f} m\n\n", tank.mode(arc.mode(0)).name,
             tank.mode(ctx.mode()).name, ctx.state()[0]);

  // The closed form, independently of the solver.
  const double T = area / valve, h_inf = pump_flow / valve;
  const double first_fill = T * std::log((h_inf - x0[0]) / (h_inf - h_high));
  const double drain = T * std::log(h_high / h_low);
  const double fill = T * std::log((h_inf - h_low) / (h_inf - h_high));

  fmt::print("{:>10}  {:<11} {:>9} {:>12} {:>12} {:>10}\n", "t [s]", "event", "h- [m]", "phase [s]", "analytic [s]",
             "error [s]");
  double t_expected = 0.0, max_error = 0.0;
  for (std::size_t e = 0; e < arc.events().size(); ++e) {
    const bool stops = arc.event_label(e) == "stop_pump";
    const double phase = e == 0 ? first_fill : (stops ? fill : drain);
    t_expected += phase;
    const double tau_minus = arc.state_before(e)[1];
    const double error = std::max(std::abs(arc.event_time(e) - t_expected), std::abs(tau_minus - phase));
    max_error = std::max(max_error, error);
    fmt::print("{:10.6f}  {:<11} {:9.6f} {:12.8f} {:12.8f} {:10.2e}\n", arc.event_time(e), arc.event_label(e),
               arc.state_before(e)[0], tau_minus, phase, error);
  }
  const std::size_t expected_events = 7;  // 3.244 s, then phases of 2.773 s (drain) and 2.425 s (fill) to t = 20 s
  const double tolerance = 1e-6;          // rtol 1e-10 over 20 s: switching times to ~1e-8 s
  const bool pass = summary.ok() && arc.events().size() == expected_events && max_error < tolerance;
  fmt::print("\n{} events (expected {}), largest deviation from the closed form {:.2e} s (tolerance {:.0e} s)\n",
             arc.events().size(), expected_events, max_error, tolerance);
  if (!pass) {
    fmt::print("hybrid_model: FAIL\n");
    return 1;
  }
  fmt::print("hybrid_model: PASS switching times match the closed form\n");
  return 0;
}
