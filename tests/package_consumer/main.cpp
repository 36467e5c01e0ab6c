// Builds against an installed hysim and touches every library: a user's own automaton simulated
// event-driven, a relay inclusion by Moreau time-stepping, and an observer designed through CSDP.
#include <cstdio>

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

int main() {
  using namespace hysim;
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "ramp", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  b.add_transition({.name = "wrap", .from = "ramp", .to = "ramp",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - 1.0; },
                    .direction = CrossingDirection::rising,
                    .reset = [](double, ConstVectorRef, ConstVectorRef, VectorRef xp) { xp[0] = 0.0; }});
  const HybridAutomaton sawtooth = b.build();
  Context ctx = sawtooth.make_context("ramp", Vector::Zero(1));
  EventDrivenOptions opt;
  opt.t_end = 3.5;
  HybridArc arc;
  const auto summary = simulate_event_driven(sawtooth, ctx, opt, arc);
  std::printf("event-driven: %s\n", summary.brief_report().c_str());

  const models::InclusionModel relay = models::relay_model({.a = 2.0, .b = 0.5, .x0 = 1.0});
  MoreauState state = make_moreau_state(relay.system, relay.map, relay.x0, 0.0, relay.input);
  MoreauOptions moreau;
  moreau.h = 1e-3;
  moreau.t_end = 2.0;
  HybridArc relay_arc;
  const auto stepped = simulate_moreau(relay.system, relay.map, state, moreau, relay_arc);
  std::printf("moreau: %s\n", stepped.brief_report().c_str());

  const models::PaperRotor rotor = models::paper_rotor();
  LureSystem transformed = rotor.system();
  transformed.A = rotor.A_tilde();
  const auto design = design_lure_observer(transformed);
  std::printf("design: %s\n", design.brief_report().c_str());

  const bool ok = summary.ok() && arc.events().size() == 3 && stepped.ok() && state.x[0] == 0.0 && design.ok();
  return ok ? 0 : 1;
}
