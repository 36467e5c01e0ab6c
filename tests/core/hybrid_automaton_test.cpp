// The core vocabulary, used the way the README shows: authoring, the mode graph, the arc.
#include <catch2/catch.hpp>
#include <boost/graph/strong_components.hpp>
#include <cmath>
#include <sstream>

#include "hysim/core/context.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/models/thermostat.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;
using Catch::Contains;

TEST_CASE("the README's authoring example bounces at the closed-form times and stops as Zeno just before t_inf = 4.0637 s") {
  HybridAutomaton::Builder b(/*state_dim=*/2);
  b.add_mode({.name = "flight", .flow = [](double, ConstVectorRef x, ConstVectorRef, VectorRef dx) {
                dx[0] = x[1];
                dx[1] = -9.81;
              }});
  b.add_transition({.name = "impact", .from = "flight", .to = "flight",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0]; },
                    .direction = CrossingDirection::falling,
                    .reset = [](double, ConstVectorRef xm, ConstVectorRef, VectorRef xp) {
                      xp[0] = 0.0;
                      xp[1] = -0.8 * xm[1];
                    }});
  const HybridAutomaton ball = b.build();
  Context ctx = ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished());
  EventDrivenOptions opt;
  opt.t_end = 5.0;
  opt.rtol = 1e-10;
  HybridArc arc;
  const EventDrivenSummary s = simulate_event_driven(ball, ctx, opt, arc);
  // Closed form: the first impact at t1 = sqrt(2 h / g) with speed v1 = g t1, then flights of
  // 2 e^k v1 / g, so impact k (from 0) is at t1 + 2 v1 e (1 - e^k) / (g (1 - e)) and they
  // accumulate at t_inf = t1 (1 + e) / (1 - e) = 4.0637 s.
  const double g = 9.81, e = 0.8, t1 = std::sqrt(2.0 * 1.0 / g), v1 = g * t1;
  const double t_inf = t1 * (1.0 + e) / (1.0 - e);
  REQUIRE(s.termination == Termination::zeno);
  REQUIRE(arc.events().size() >= 30);
  for (std::size_t k = 0; k < 20; ++k) {
    const double t_k = t1 + 2.0 * v1 * e * (1.0 - std::pow(e, static_cast<double>(k))) / (g * (1.0 - e));
    CHECK(arc.events()[k].time == Approx(t_k).epsilon(1e-7));
  }
  // The run stops before t_inf, once the bounces are too small to resolve: a bounce whose apex is
  // about atol high lasts T = 2 sqrt(2 atol / g), and those after it add up to T / (1 - e). The
  // stop lies within a few such tails of t_inf (measured: 2 of them at atol = 1e-10, 1e-12, 1e-14).
  const double unresolved_tail = 2.0 * std::sqrt(2.0 * opt.atol / g) / (1.0 - e);
  INFO("t_inf - t_final = " << t_inf - s.t_final << ", tail at atol: " << unresolved_tail << ", events "
                            << arc.events().size());
  CHECK(s.t_final < t_inf);
  CHECK(s.t_final > t_inf - 5.0 * unresolved_tail);
  // README: "the impacts accumulate at t = 4.0637 s" (also `hysim list`): five significant digits,
  // so the closed form (9 t1 for e = 0.8: 4.063710) must round to 4.0637, [4.06365, 4.06375).
  CHECK(t_inf >= 4.06365);
  CHECK(t_inf < 4.06375);
  // README: "the Zeno stop at t_inf = 4.0637 s", as scripts/reproduce.sh runs it (rtol 1e-10,
  // atol 1e-14): the stop lies within a few unresolved tails (2 sqrt(2 atol / g) / (1 - e) =
  // 4.5e-7 s at atol 1e-14) below t_inf, so it rounds to 4.0637 too. (At the example's default
  // atol 1e-10 the tail is 4.5e-5 s and the stop, 4.06360, is "just before t_inf", as above.)
  opt.atol = 1e-14;
  Context fine = ball.make_context("flight", (Vector(2) << 1.0, 0.0).finished());
  HybridArc fine_arc;
  const EventDrivenSummary stop = simulate_event_driven(ball, fine, opt, fine_arc);
  INFO("stop at atol 1e-14: t = " << stop.t_final);
  REQUIRE(stop.termination == Termination::zeno);
  CHECK(stop.t_final < t_inf);
  CHECK(stop.t_final >= 4.06365);
}

TEST_CASE("the mode graph is a Boost.Graph with one vertex per mode and one edge per transition") {
  const auto thermostat = models::thermostat({});
  const ModeGraph& g = thermostat.graph();
  CHECK(boost::num_vertices(g) == 2);
  CHECK(boost::num_edges(g) == 2);
  CHECK(g[0].name == "heating");
  std::vector<int> component(boost::num_vertices(g));
  CHECK(boost::strong_components(g, component.data()) == 1);  // heating <-> cooling is one cycle
  const std::string dot = thermostat.to_dot("room");
  CHECK_THAT(dot, Contains("digraph") && Contains("label=\"too_warm (rising)\"") && Contains("label=\"room\""));
}

TEST_CASE("transitions leave a mode in priority order, ties by declaration") {
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "m", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  auto guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0]; };
  b.add_transition({.name = "first", .from = "m", .to = "m", .guard = guard});
  b.add_transition({.name = "urgent", .from = "m", .to = "m", .guard = guard, .priority = 5});
  b.add_transition({.name = "second", .from = "m", .to = "m", .guard = guard});
  const auto ha = b.build();
  const auto out = ha.transitions_from(0);
  REQUIRE(out.size() == 3);
  CHECK(ha.transition(out[0]).name == "urgent");
  CHECK(ha.transition(out[1]).name == "first");
  CHECK(ha.transition(out[2]).name == "second");
  CHECK(ha.guard_dim(0) == 3);
}

TEST_CASE("a hybrid arc keeps both states of a jump and writes them as CSV") {
  HybridArc arc({"a", "b"}, 2);
  const Vector x0 = (Vector(2) << 1.0, 2.0).finished();
  const Vector x1 = (Vector(2) << 3.0, -4.5).finished();
  arc.add_sample(0.0, 0, 0, x0);
  const std::size_t label = arc.add_label("go");
  CHECK(arc.add_label("go") == label);
  arc.add_event(0.25, 0, 0, 1, label, x0, x1);
  REQUIRE(arc.events().size() == 1);
  CHECK(arc.state_before(0)[1] == 2.0);
  CHECK(arc.state_after(0)[1] == -4.5);
  std::ostringstream samples, events;
  arc.write_csv(samples);
  arc.write_events_csv(events);
  CHECK(samples.str() == "t,j,mode,x0,x1\n0,0,a,1,2\n");
  CHECK(events.str() == "t,j,from,to,guard,x_minus0,x_minus1,x_plus0,x_plus1\n0.25,0,a,b,go,1,2,3,-4.5\n");
}

TEST_CASE("an automaton with an output gives it to couplings and users") {
  HybridAutomaton::Builder b(2, 1);
  b.set_output(1, [](double, ConstVectorRef x, ConstVectorRef u, VectorRef y) { y[0] = x[0] + u[0]; });
  b.add_mode({.name = "m", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx.setZero(); }});
  const auto ha = b.build();
  Vector y(1);
  ha.output(0, 0.0, (Vector(2) << 2.0, 0.0).finished(), Vector::Ones(1), y);
  CHECK(y[0] == 3.0);

  HybridAutomaton::Builder missing(1);
  missing.set_output(1);
  missing.add_mode({.name = "silent", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx.setZero(); }});
  CHECK_THROWS_WITH(missing.build(), Contains("mode 'silent' has no output"));
}

TEST_CASE("every enum has a to_string") {
  CHECK(to_string(CrossingDirection::falling) == "falling");
  CHECK(crossing_direction_from_string("rising") == CrossingDirection::rising);
  CHECK(!crossing_direction_from_string("sideways").has_value());
  CHECK(to_string(Termination::zeno) == "zeno");
  CHECK(to_string(MultistepMethod::adams) == "adams");
}
