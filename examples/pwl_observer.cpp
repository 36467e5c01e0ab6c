// Example (c): a switched observer for a PWL plant of your own, designed by LMIs and run coupled.
//
// The plant: a series RLC circuit whose resistor is a diode-like piecewise-linear conductance,
// g(v) = G1 v for v <= 0 (blocking) and G2 v for v > 0 (conducting), driven by a current source
// u(t) = U sin(omega t). State x = (v, i): capacitor voltage, inductor current.
//
//   Cap v' = u - g(v) - i,   Lind i' = v - R i,   y = i   (only the current is measured)
//
// Bimodal PWL system (1): mode1 where H'x = v <= 0 (A1 with G1), mode2 where v > 0 (A2 with G2);
// A1 - A2 is a multiple of H', so the vector field is continuous across v = 0.
//
// The observer (2) switches with the region of its own estimate of v, which it never measures:
//   xhat' = A_j xhat + B u + L_j (y - C xhat),  j = region of xhat.
// Its gains L1, L2 come from the LMI design (Theorem II.1, solved by CSDP); the certificate
// (P, the multipliers, mu) is re-checked from the plant's own matrices, and it bounds the error:
//   e'e(t) <= (lambda_max(P) / lambda_min(P)) e'e(0) exp(-alpha t).
// Check: plant and observer run as one coupled automaton on the event-driven solver, and e'e
// stays below that bound at every sample while plant and estimate switch modes.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

int main() {
  const double cap = 1.0, lind = 1.0, res = 0.5, g_block = 0.2, g_conduct = 2.0;  // F, H, Ohm, S, S
  const double amplitude = 2.0, omega = 2.0;                                      // A, rad/s

  // One description, taken by the design, the observer and the coupling alike.
  const PwlSystem plant = PwlSystem::from(BimodalPwlSystem{
      .A1 = (Matrix(2, 2) << -g_block / cap, -1 / cap, 1 / lind, -res / lind).finished(),
      .A2 = (Matrix(2, 2) << -g_conduct / cap, -1 / cap, 1 / lind, -res / lind).finished(),
      .B = (Matrix(2, 1) << 1 / cap, 0).finished(),
      .C = (Matrix(1, 2) << 0, 1).finished(),
      .H = (Vector(2) << 1, 0).finished()});  // modes "mode1" (v <= 0), "mode2" (v > 0)

  // Gains by LMI design (default objective: the largest certified decay rate alpha).
  const PwlObserverDesign design = design_pwl_observer(plant);
  fmt::print("{}\n", design.brief_report());
  if (!design.ok()) {
    fmt::print("pwl_observer: FAIL (design not certified)\n");
    return 1;
  }
  for (std::size_t j = 0; j < design.L.size(); ++j)
    fmt::print("L{} = [{:.4f}, {:.4f}]'\n", j + 1, design.L[j](0, 0), design.L[j](1, 0));

  // The certificate, re-checked here from the plant's matrices alone.
  const PwlCertificate recheck = check_pwl_certificate(plant, design);
  for (const PwlLmiCheck& lmi : recheck.lmis)
    fmt::print("  LMI {}: largest eigenvalue {:.3e} (scale {:.3e})\n", lmi.name, lmi.max_eigenvalue, lmi.scale);
  fmt::print("certificate re-check: {}; bound e'e(t) <= {:.4g} e'e(0) exp(-{:.4g} t)\n",
             recheck.passed ? "passed" : "FAILED " + recheck.failure, design.bound.prefactor, design.bound.rate);

  // Plant and observer as one automaton: state [x; xhat], modes "plant_mode|observer_mode"; the
  // layout says where each component lives in the stacked state and which one an event moved.
  const CoupledAutomaton coupled = couple_pwl_plant_and_observer(plant, design.L);
  const CouplingLayout& layout = coupled.layout;
  const Vector x0 = (Vector(2) << 1.0, 0.0).finished();     // plant starts conducting
  const Vector xhat0 = (Vector(2) << -1.0, 0.5).finished();  // estimate starts blocking
  Vector z0(4);
  layout.state(z0, "plant") = x0;
  layout.state(z0, "observer") = xhat0;
  const InputSignal source = [=](double t, VectorRef u) { u[0] = amplitude * std::sin(omega * t); };
  Context ctx = coupled.automaton.make_context(z0, 0.0, source, /*input_time_scale=*/1.0 / omega);

  EventDrivenOptions options;
  options.t_end = 10.0;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  options.output_interval = 0.01;
  HybridArc arc;
  const EventDrivenSummary summary = simulate_event_driven(coupled.automaton, ctx, options, arc);
  fmt::print("\n{}\n", summary.brief_report());
  fmt::print("started in {}; switches: plant {}, observer {}\n", arc.mode_name(0),
             count_events(arc, "plant."), count_events(arc, "observer."));
  for (const auto& [mode, seconds] : mode_durations(arc)) fmt::print("  {:<12} {:6.3f} s\n", mode, seconds);

  // e'e against the certified bound at every sample (a floor for rounding once e is ~1e-12).
  const double e0 = (xhat0 - x0).squaredNorm();
  double worst_ratio = 0.0, worst_t = 0.0;
  const auto squared_error = [&](std::size_t i) {
    const Vector z = arc.state(i);
    return (layout.state(z, "observer") - layout.state(z, "plant")).squaredNorm();
  };
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const double ee = squared_error(i);
    const double ratio = ee / (design.bound.squared_error_bound(e0, arc.time(i)) + 1e-24 * e0);
    if (ratio > worst_ratio) worst_ratio = ratio, worst_t = arc.time(i);
  }
  fmt::print("\n{:>6} {:>12} {:>12}\n", "t [s]", "e'e", "bound");
  for (double t : {0.0, 1.0, 2.0, 5.0, 10.0}) {
    const std::size_t i = arc.sample_at(t);
    fmt::print("{:6.2f} {:12.4e} {:12.4e}\n", arc.time(i), squared_error(i), design.bound.squared_error_bound(e0, arc.time(i)));
  }
  fmt::print("largest e'e / bound: {:.3f} (at t = {:.2f} s)\n", worst_ratio, worst_t);

  const bool switched = count_events(arc, "plant.") >= 2 && count_events(arc, "observer.") >= 2;
  if (!(summary.ok() && recheck.passed && switched && worst_ratio <= 1.0)) {
    fmt::print("pwl_observer: FAIL\n");
    return 1;
  }
  fmt::print("pwl_observer: PASS e'e stays under the certified bound (alpha = {:.4g} 1/s)\n", design.bound.rate);
  return 0;
}
