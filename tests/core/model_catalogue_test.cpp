// The model catalogue as a user meets it: their own model joins it by one call, is found by name
// (as `hysim simulate` finds it), built from its parameter values, started from its state and run;
// a name already taken, or an entry that could not run, is refused with a message that says why.
#include <catch2/catch.hpp>

#include <limits>

#include "hysim/core/errors.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/models/catalogue.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;
using namespace hysim::models;
using Catch::Contains;

namespace {

// A tank filled at `inflow` until its level reaches `high`, then drained at `outflow` until it
// falls to `low`. Each mode's invariant says where it can be: filling up to high, draining down to
// low, and never below an empty tank. Between low and high both can (hysteresis).
HybridAutomaton tank(double inflow, double outflow, double low, double high) {
  if (!(inflow > 0.0 && outflow > 0.0 && 0.0 < low && low < high)) throw ModelError("tank: need inflow, outflow > 0 and 0 < low < high");
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "filling",
              .flow = [inflow](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = inflow; },
              .invariant = [high](double, ConstVectorRef x, ConstVectorRef, VectorRef c) {
                c[0] = x[0];
                c[1] = high - x[0];
              },
              .invariant_dim = 2});
  b.add_mode({.name = "draining",
              .flow = [outflow](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = -outflow; },
              .invariant = [low](double, ConstVectorRef x, ConstVectorRef, VectorRef c) { c[0] = x[0] - low; },
              .invariant_dim = 1});
  b.add_transition({.name = "full", .from = "filling", .to = "draining",
                    .guard = [high](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - high; },
                    .direction = CrossingDirection::rising});
  b.add_transition({.name = "low", .from = "draining", .to = "filling",
                    .guard = [low](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - low; },
                    .direction = CrossingDirection::falling});
  return b.build();
}

HybridModelEntry tank_entry() {
  return {.name = "tank",
          .description = "a tank filled below 1 m and drained above 2 m",
          .parameters = {{"inflow", 0.5, "m/s", "level rise while filling, > 0"},
                         {"outflow", 0.25, "m/s", "level fall while draining, > 0"},
                         {"low", 1.0, "m", "filling starts when the level falls to it"},
                         {"high", 2.0, "m", "draining starts when the level rises to it"}},
          .states = {{"level", "m"}},
          .build = [](const ParameterValues& p) { return tank(p["inflow"], p["outflow"], p["low"], p["high"]); },
          .initial_state = Vector::Constant(1, 0.0),
          .default_t_end = 18.0,
          .allowed_states = "0 <= level (a tank is never less than empty)",
          .overlap_mode = "filling"};
}

// Registered once per process: sections re-run the test case, the catalogue keeps its entries.
const HybridModelEntry& registered_tank() {
  static const HybridModelEntry& entry = register_hybrid_model(tank_entry());
  return entry;
}

}  // namespace

TEST_CASE("catalogue: a user registers a tank, finds it by name, builds it, starts it from its state and runs it") {
  const HybridModelEntry& registered = registered_tank();

  const HybridModelEntry* found = find_hybrid_model("tank");
  REQUIRE(found == &registered);
  CHECK(find_inclusion_model("tank") == nullptr);
  CHECK_THAT(model_names(), Contains("bouncing-ball") && Contains("tank") && Contains("relay"));

  ParameterValues p = found->defaults();
  p.set("inflow", 0.5);  // the default, set by name as a front end would
  const HybridAutomaton automaton = found->automaton(p);

  SECTION("from an empty tank: only filling admits the state, and the level cycles between low and high") {
    Context ctx = found->make_context(automaton, p, found->initial_state);
    CHECK(automaton.mode(ctx.mode()).name == "filling");
    EventDrivenOptions options;
    options.t_end = found->default_t_end;
    options.rtol = 1e-10;
    HybridArc arc;
    const EventDrivenSummary summary = simulate_event_driven(automaton, ctx, options, arc);
    REQUIRE(summary.ok());
    // 0 -> 2 m at 0.5 m/s: t = 4; then 2 -> 1 m at 0.25 m/s takes 4 s and 1 -> 2 m takes 2 s.
    const std::vector<double> expected = {4.0, 8.0, 10.0, 14.0, 16.0};
    REQUIRE(arc.events().size() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) CHECK(arc.events()[k].time == Approx(expected[k]).epsilon(1e-9));
    CHECK(arc.event_label(0) == "full");
    CHECK(arc.event_label(1) == "low");
  }
  SECTION("above high only draining admits the state; inside the band the entry's overlap mode starts") {
    CHECK(automaton.mode(found->make_context(automaton, p, Vector::Constant(1, 2.5)).mode()).name == "draining");
    CHECK(automaton.mode(found->make_context(automaton, p, Vector::Constant(1, 1.5)).mode()).name == "filling");
  }
  SECTION("a level below empty is refused, naming the model, the state and what it must satisfy") {
    CHECK_THROWS_AS(found->make_context(automaton, p, Vector::Constant(1, -0.5)), ArgumentError);
    CHECK_THROWS_WITH(found->make_context(automaton, p, Vector::Constant(1, -0.5)),
                      Contains("tank") && Contains("level = -0.5 m") && Contains("never less than empty") && Contains("'filling'"));
  }
  SECTION("parameter values are set by name and checked") {
    CHECK_THROWS_WITH(p.set("inflw", 1.0), Contains("no parameter 'inflw'") && Contains("inflow, outflow, low, high"));
    CHECK_THROWS_AS(p.set("inflow", std::numeric_limits<double>::infinity()), ArgumentError);
    p.set("low", 3.0);  // above high: the model itself refuses it
    CHECK_THROWS_AS(found->automaton(p), ModelError);
  }
}

TEST_CASE("catalogue: a name already taken, or an entry that could not run, is refused") {
  registered_tank();
  SECTION("the same name again, of either kind, is refused") {
    CHECK_THROWS_WITH(register_hybrid_model(tank_entry()), Contains("'tank'") && Contains("already has a model"));
    HybridModelEntry ball = tank_entry();
    ball.name = "bouncing-ball";
    CHECK_THROWS_WITH(register_hybrid_model(ball), Contains("'bouncing-ball'") && Contains("already has a model"));
    CHECK_THROWS_WITH(register_inclusion_model({.name = "tank", .states = {{"x", ""}},
                                                .build = [](const ParameterValues&) { return relay_model(); }}),
                      Contains("register_inclusion_model") && Contains("already has a model"));
    CHECK(hybrid_model_names().find("tank") == hybrid_model_names().rfind("tank"));  // listed once
  }
  SECTION("an entry that could not run is refused, naming the problem") {
    HybridModelEntry e = tank_entry();
    e.name = "";
    CHECK_THROWS_WITH(register_hybrid_model(e), Contains("the name is empty"));
    e.name = "my tank";
    CHECK_THROWS_WITH(register_hybrid_model(e), Contains("spaces or commas"));
    e = tank_entry();
    e.name = "tank-2";
    e.build = {};
    CHECK_THROWS_WITH(register_hybrid_model(e), Contains("'tank-2'") && Contains("no build function"));
    e = tank_entry();
    e.name = "tank-2";
    e.initial_state = Vector::Zero(2);
    CHECK_THROWS_WITH(register_hybrid_model(e), Contains("initial state has 2 entries"));
    e = tank_entry();
    e.name = "tank-2";
    e.default_t_end = 0.0;
    CHECK_THROWS_WITH(register_hybrid_model(e), Contains("default_t_end = 0"));
    e = tank_entry();
    e.name = "tank-2";
    e.parameters.push_back(e.parameters.front());
    CHECK_THROWS_WITH(register_hybrid_model(e), Contains("'inflow' is named twice"));
    CHECK(find_hybrid_model("tank-2") == nullptr);  // nothing refused joined the catalogue
  }
}

TEST_CASE("catalogue: a user's inclusion joins it the same way and builds with its own initial state") {
  static const InclusionModelEntry& relay = register_inclusion_model(
      {.name = "steep-relay",
       .description = "xdot in -2 sign(x) + 0.5",
       .parameters = {{"x0", 3.0, "", "initial state"}},
       .states = {{"x", ""}},
       .build = [](const ParameterValues& p) { return relay_model({.a = 2.0, .b = 0.5, .x0 = p["x0"]}); }});
  REQUIRE(find_inclusion_model("steep-relay") == &relay);
  const InclusionModel model = relay.model(relay.defaults());
  CHECK(model.x0[0] == 3.0);
  CHECK(relay_arrival_time({.a = 2.0, .b = 0.5, .x0 = 3.0}) == Approx(2.0));
  CHECK_THAT(inclusion_model_names(), Contains("belt-friction") && Contains("steep-relay"));
}
