// Builds against an installed hysim: a user's own model, simulated event-driven.
#include <cstdio>

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/models/bouncing_ball.hpp"
#include "hysim/solvers/event_driven.hpp"

int main() {
  using namespace hysim;
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "ramp", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  b.add_transition({.name = "wrap", .from = "ramp", .to = "ramp",
                    .guard = [](double, ConstVectorRef x, VectorRef g) { g[0] = x[0] - 1.0; },
                    .direction = CrossingDirection::rising,
                    .reset = [](double, ConstVectorRef, VectorRef xp) { xp[0] = 0.0; }});
  const HybridAutomaton sawtooth = b.build();
  Context ctx = sawtooth.make_context("ramp", Vector::Zero(1));
  EventDrivenOptions opt;
  opt.t_end = 3.5;
  HybridArc arc;
  const auto summary = simulate_event_driven(sawtooth, ctx, opt, arc);
  std::printf("%s\n", summary.brief_report().c_str());
  const auto ball = models::bouncing_ball({});
  return (summary.ok() && arc.events().size() == 3 && ball.mode_count() == 1) ? 0 : 1;
}
