// Time-triggered transitions: a sampler that holds z = x every T fires exactly at phase + k T
// over a long run, applies its reset, and shares the run with a state event (before it, and at
// the same instant, where priority decides the order).
#include <catch2/catch.hpp>
#include <cmath>

#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

constexpr double kPhase = 0.05;
constexpr double kPeriod = 0.1;

// State (x, z): x' = 1, z' = 0, in modes "before" and "after" (the state event "cross": x rises
// through `level`). Both modes hold a sampler "sample" (z+ = x-) with the same clock.
HybridAutomaton sampled_clock(double level, int sample_priority) {
  HybridAutomaton::Builder b(2);
  auto flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) {
    dx[0] = 1.0;
    dx[1] = 0.0;
  };
  b.add_mode({.name = "before", .flow = flow});
  b.add_mode({.name = "after", .flow = flow});
  auto hold = [](double, ConstVectorRef xm, ConstVectorRef, VectorRef xp) {
    xp[0] = xm[0];
    xp[1] = xm[0];
  };
  for (const char* mode : {"before", "after"})
    b.add_transition({.name = "sample", .from = mode, .to = mode, .reset = hold, .priority = sample_priority,
                      .period = kPeriod, .phase = kPhase});
  b.add_transition({.name = "cross", .from = "before", .to = "after",
                    .guard = [level](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - level; },
                    .direction = CrossingDirection::rising});
  return b.build();
}

}  // namespace

TEST_CASE("a sampler fires exactly at phase + k period over 10^4 periods, with a state event in between") {
  const auto ha = sampled_clock(2.5, 0);
  auto ctx = ha.make_context("before", Vector::Zero(2));
  EventDrivenOptions opt;
  opt.t_end = 1000.0;
  HybridArc arc;
  const auto s = simulate_event_driven(ha, ctx, opt, arc);
  INFO(s.brief_report());
  REQUIRE(s.ok());
  long k = 0;
  int crossings = 0;
  for (std::size_t e = 0; e < arc.events().size(); ++e) {
    const auto& ev = arc.events()[e];
    if (arc.event_label(e) == "cross") {
      ++crossings;
      CHECK(ev.time == Approx(2.5).epsilon(1e-9));
      CHECK(arc.mode_names()[ev.to] == "after");
      continue;
    }
    REQUIRE(arc.event_label(e) == "sample");
    CHECK(ev.time == kPhase + static_cast<double>(k) * kPeriod);  // exact: no accumulated sum
    CHECK(arc.state_after(e)[1] == arc.state_before(e)[0]);        // the reset: z+ = x-
    CHECK(arc.state_before(e)[0] == Approx(ev.time).epsilon(1e-9));  // x = t
    ++k;
  }
  CHECK(crossings == 1);
  CHECK(k == 10000);  // 0.05, 0.15, ..., 999.95
  CHECK(arc.mode_names()[ctx.mode()] == "after");
}

TEST_CASE("a state event at a sampling instant: priority decides the order, each fires once") {
  // x = t reaches 2.55 at the sampling instant k = 25 (time 0.05 + 25 * 0.1).
  const double instant = kPhase + 25.0 * kPeriod;
  for (int sample_priority : {1, -1}) {
    const auto ha = sampled_clock(instant, sample_priority);
    auto ctx = ha.make_context("before", Vector::Zero(2));
    EventDrivenOptions opt;
    opt.t_end = 3.0;
    opt.rtol = 1e-12;
    opt.atol = 1e-14;
    HybridArc arc;
    const auto s = simulate_event_driven(ha, ctx, opt, arc);
    INFO("sample priority " << sample_priority << ": " << s.brief_report());
    REQUIRE(s.ok());
    std::vector<std::string> labels_at_instant;
    int samples = 0;
    for (std::size_t e = 0; e < arc.events().size(); ++e) {
      if (std::abs(arc.events()[e].time - instant) < 1e-9) labels_at_instant.push_back(arc.event_label(e));
      if (arc.event_label(e) == "sample") ++samples;
    }
    CHECK(samples == 30);  // 0.05 ... 2.95: the shared clock fires once at the instant
    const std::vector<std::string> expected =
        sample_priority > 0 ? std::vector<std::string>{"sample", "cross"} : std::vector<std::string>{"cross", "sample"};
    CHECK(labels_at_instant == expected);
  }
}

TEST_CASE("a time-triggered transition with a guard, or a non-finite phase, is refused") {
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "m", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 0.0; }});
  b.add_transition({.name = "tick", .from = "m", .to = "m",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0]; }, .period = 1.0});
  CHECK_THROWS_WITH(b.build(), Catch::Contains("'tick'") && Catch::Contains("time-triggered"));
  HybridAutomaton::Builder c(1);
  c.add_mode({.name = "m", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 0.0; }});
  c.add_transition({.name = "tick", .from = "m", .to = "m", .period = 1.0, .phase = INFINITY});
  CHECK_THROWS_WITH(c.build(), Catch::Contains("'tick'") && Catch::Contains("phase"));
}
