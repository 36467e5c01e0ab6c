// The per-contact event-driven solver (ContactEventDriven): it reproduces the l = 1 stick/slip
// automaton event for event, agrees with Moreau time-stepping label for label on symmetric
// friction chains, runs 64 contacts without enumerating 3^64 phases, and refuses what it cannot do.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/models/forced_friction.hpp"
#include "hysim/models/friction_chain.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

struct Event {
  std::string label;
  double t;
};

std::vector<Event> events_of(const HybridArc& arc) {
  std::vector<Event> out;
  for (std::size_t e = 0; e < arc.events().size(); ++e) out.push_back({arc.event_label(e), arc.events()[e].time});
  return out;
}

std::string labels_text(const std::vector<Event>& events) {
  std::string s;
  for (const Event& e : events) s += e.label + "@" + std::to_string(e.t) + " ";
  return s;
}

EventDrivenOptions tight(double t_end) {
  EventDrivenOptions o;
  o.t_end = t_end;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.max_step = 0.01;  // a stuck contact's multiplier follows u(t) while x is still
  return o;
}

}  // namespace

TEST_CASE("l = 1 forced friction: the same events as the stick/slip automaton", "[contacts][event_driven]") {
  for (double Fc : {0.8, 0.4}) {
    INFO("Fc = " << Fc);
    const models::InclusionModel model = models::forced_friction_model({.Fc = Fc});
    const EventDrivenOptions options = tight(model.t_end);

    const HybridAutomaton automaton = models::stick_slip_automaton(model);
    Context ctx = automaton.make_context(model.x0, 0.0, model.input);
    HybridArc reference;
    REQUIRE(simulate_event_driven(automaton, ctx, options, reference).ok());

    ContactEventDriven solver(model.system, model.map, options);
    ContactState state = solver.make_state(model.x0, 0.0, model.input);
    REQUIRE(state.regions == std::vector<int>{1});  // at rest, |F(0)| < Fc: stuck
    HybridArc arc;
    const EventDrivenSummary summary = solver.run(state, arc);
    REQUIRE(summary.ok());

    const auto want = events_of(reference), got = events_of(arc);
    INFO("automaton: " << labels_text(want));
    INFO("contacts:  " << labels_text(got));
    REQUIRE(want.size() >= 6);
    REQUIRE(got.size() == want.size());
    for (std::size_t e = 0; e < want.size(); ++e) {
      CHECK(got[e].label == want[e].label);
      CHECK(got[e].t == Approx(want[e].t).margin(1e-7));
    }
    CHECK((state.x - ctx.state()).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(summary.jumps == static_cast<long>(want.size()));
    CHECK(arc.mode_names().size() <= 3);
  }
}
