// Comparing two runs: states on a grid, events by label and time, the observed order. The arcs
// are written by hand (a ball dropped from rest, bouncing with restitution 1/2, as two "solvers"
// would record it) so every expected figure is known exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "hysim/core/errors.hpp"
#include "hysim/core/run_comparison.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

// Height and velocity of a ball dropped from 1 m (g = 10), sampled every `dt` on [0, t_end],
// bouncing (v -> -e v) at `bounce`; `shift` moves the recorded states (a solver's error).
HybridArc ball(double bounce, double dt, double t_end, double shift = 0.0, double e = 0.5) {
  HybridArc arc({"fall"}, 2);
  const std::size_t label = arc.add_label("bounce");
  auto state = [&](double t) {
    Vector x(2);
    if (t <= bounce) {
      x << 1.0 - 5.0 * t * t, -10.0 * t;
    } else {
      const double v0 = e * 10.0 * bounce, s = t - bounce;  // e times the impact speed, upwards
      x << 1.0 - 5.0 * bounce * bounce + v0 * s - 5.0 * s * s, v0 - 10.0 * s;
    }
    return Vector(x.array() + shift);
  };
  int j = 0;
  for (int k = 0; k * dt <= t_end + 1e-12; ++k) {
    const double t = k * dt;
    if (j == 0 && t > bounce) {  // the jump, with its two samples at the same time
      Vector before = state(bounce), after = before;
      after[1] = -e * before[1];
      arc.add_sample(bounce, 0, 0, before);
      arc.add_event(bounce, 0, 0, 0, label, before, after);
      arc.add_sample(bounce, 1, 0, after);
      j = 1;
    }
    arc.add_sample(t, j, 0, state(t));
  }
  return arc;
}

HybridArc events(const std::vector<std::pair<std::string, double>>& log) {
  HybridArc arc({"q"}, 1);
  const Vector x = Vector::Zero(1);
  int j = 0;
  for (const auto& [label, t] : log) {
    arc.add_event(t, j, 0, 0, arc.add_label(label), x, x);
    ++j;
  }
  return arc;
}

}  // namespace

TEST_CASE("state error on a grid: the states each arc records at the grid times, x- at a jump") {
  const HybridArc reference = ball(0.4, 0.1, 1.0);
  // A run whose states are off by 1e-3 everywhere: the error is that, wherever it is read.
  const HybridArc shifted = ball(0.4, 0.1, 1.0, 1e-3);
  const std::vector<double> grid = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  const StateError same = max_state_error(shifted, reference, grid, {.time_tolerance = 1e-9});
  CHECK(same.max == Approx(1e-3).epsilon(1e-9));
  CHECK(same.compared == 6);
  CHECK(same.skipped == 0);

  // The same ball recorded on a finer step (0.05): the grid times are among its samples.
  const HybridArc fine = ball(0.4, 0.05, 1.0);
  CHECK(max_state_error(fine, reference, grid, {.time_tolerance = 1e-9}).max == Approx(0.0).margin(1e-12));

  // A run that bounces 0.015 s late: at the grid time 0.41, between the two bounces, one run is
  // still falling (v = -4.1) while the other rises (v = 1.9): the error is the jump, 6.
  const HybridArc late = ball(0.415, 0.01, 1.0);
  const HybridArc dense_reference = ball(0.4, 0.01, 1.0);
  std::vector<double> dense;
  for (int k = 0; k <= 100; ++k) dense.push_back(0.01 * k);
  const StateError across = max_state_error(late, dense_reference, dense, {.time_tolerance = 1e-9});
  CHECK(across.max == Approx(6.0).epsilon(1e-9));
  CHECK(across.at == Approx(0.41));
  // Leaving out the grid times within 0.022 of either bounce (0.38 .. 0.43: six of them) keeps
  // only the error the late bounce leaves behind: the velocity, off by 0.225 from then on.
  const StateError away = max_state_error(late, dense_reference, dense, {.time_tolerance = 1e-9, .skip_near_events = 0.022});
  CHECK(away.skipped == 6);
  CHECK(away.compared == 101 - 6);
  CHECK(away.max == Approx(0.225).epsilon(1e-9));

  // At the jump itself each arc gives x-: a run with another restitution agrees there, and
  // differs from the next sample on.
  const HybridArc bouncier = ball(0.4, 0.1, 1.0, 0.0, 0.8);
  CHECK(max_state_error(bouncier, reference, std::vector<double>{0.4}).max == 0.0);
  CHECK(max_state_error(bouncier, reference, std::vector<double>{0.4, 0.5}, {.time_tolerance = 1e-9}).max ==
        Approx(0.3 * 4.0).epsilon(1e-9));  // the velocities after the bounce: 3.2 - 1 against 2 - 1
}

TEST_CASE("state error on a grid refuses what it cannot compare, naming the time") {
  const HybridArc reference = ball(0.4, 0.1, 1.0);
  const HybridArc coarse = ball(0.4, 0.2, 1.0);
  CHECK_THROWS_WITH(max_state_error(coarse, reference, std::vector<double>{0.0, 0.3}, {.time_tolerance = 1e-9}),
                    Contains("the run has no sample within 1e-09 of t = 0.3"));
  CHECK_THROWS_WITH(max_state_error(reference, coarse, std::vector<double>{0.5}), Contains("the reference has no sample"));
  CHECK_THROWS_WITH(max_state_error(reference, reference, std::vector<double>{0.2, 0.1}), Contains("grid times decrease"));
  CHECK_THROWS_WITH(max_state_error(HybridArc({"q"}, 3), reference, std::vector<double>{}), Contains("the run has 3 states, the reference 2"));
  // A diverged run is not close to anything.
  HybridArc diverged({"fall"}, 2);
  diverged.add_sample(0.0, 0, 0, reference.state(0));
  diverged.add_sample(0.1, 0, 0, Vector::Constant(2, std::nan("")));
  CHECK_THROWS_WITH(max_state_error(diverged, reference, std::vector<double>{0.0, 0.1}, {.time_tolerance = 1e-9}),
                    Contains("the run's state at t = 0.1 is not finite"));
  CHECK_THROWS_WITH(final_state_error(diverged, reference), Contains("not finite"));
}

TEST_CASE("final state error: the last samples, after a final jump") {
  const HybridArc reference = ball(0.4, 0.1, 1.0);
  CHECK(final_state_error(ball(0.4, 0.1, 1.0, 0.25), reference) == Approx(0.25).epsilon(1e-12));
  HybridArc jumped = reference;
  const Vector x = reference.state(reference.size() - 1);
  Vector after = x;
  after[1] = -0.5 * x[1];
  jumped.add_event(1.0, 1, 0, 0, jumped.add_label("bounce"), x, after);
  jumped.add_sample(1.0, 2, 0, after);
  CHECK(final_state_error(jumped, reference) == Approx(1.5 * std::abs(x[1])).epsilon(1e-12));
  CHECK_THROWS_WITH(final_state_error(HybridArc({"q"}, 2), reference), Contains("the run has no samples"));
}

TEST_CASE("events are paired by label and time, the missed and the extra ones are named") {
  const HybridArc reference = events({{"slip+->stick", 1.0}, {"stick->slip-", 2.0}, {"slip-->stick", 3.0}, {"stick->slip+", 4.0}});

  SECTION("the same changes, each a little late: all paired, in order") {
    const HybridArc run = events({{"slip+->stick", 1.01}, {"stick->slip-", 2.03}, {"slip-->stick", 3.02}, {"stick->slip+", 4.0}});
    const EventMatch m = match_events(run, reference, 0.05);
    CHECK(m.complete());
    CHECK(m.same_sequence);
    REQUIRE(m.pairs.size() == 4);
    CHECK(m.pairs[1].run == 1);
    CHECK(m.pairs[1].reference == 1);
    CHECK(m.pairs[1].gap == Approx(0.03));
    CHECK(m.max_gap == Approx(0.03));
    // A tolerance tighter than the gaps leaves them unpaired on both sides.
    const EventMatch tight = match_events(run, reference, 0.025);
    CHECK(tight.pairs.size() == 3);
    CHECK(tight.unmatched_run == std::vector<std::size_t>{1});
    CHECK(tight.unmatched_reference == std::vector<std::size_t>{1});
    CHECK(tight.same_sequence);  // the labels alone still agree
  }

  SECTION("a run that misses one stick phase and has one reversal the reference does not") {
    const HybridArc run = events({{"slip+->stick", 1.0}, {"stick->slip-", 2.0}, {"slip-->slip+", 3.5}});
    const EventMatch m = match_events(run, reference, 0.1);
    CHECK_FALSE(m.complete());
    CHECK_FALSE(m.same_sequence);
    CHECK(m.pairs.size() == 2);
    CHECK(m.unmatched_run == std::vector<std::size_t>{2});              // slip- -> slip+
    CHECK(m.unmatched_reference == std::vector<std::size_t>{2, 3});    // the stick at 3 and its end at 4
    CHECK(m.max_gap == 0.0);
  }

  SECTION("with no tolerance the k-th event of a label pairs with the k-th, however far") {
    const HybridArc run = events({{"stick->slip+", 0.5}, {"slip+->stick", 1.5}, {"slip+->stick", 7.0}});
    const EventMatch m = match_events(run, reference);
    CHECK(m.pairs.size() == 2);
    CHECK(m.max_gap == Approx(3.5));                                   // stick->slip+: 0.5 against 4
    CHECK(m.unmatched_run == std::vector<std::size_t>{2});              // the second slip+->stick
    CHECK(m.unmatched_reference == std::vector<std::size_t>{1, 2});    // stick->slip-, slip-->stick
    // With a tolerance, events too far apart stay unpaired (stick->slip+ at 0.5 and at 4).
    const EventMatch near = match_events(run, reference, 0.6);
    CHECK(near.pairs.size() == 1);
    CHECK(near.pairs[0].run == 1);
    CHECK(near.pairs[0].reference == 0);
  }

  CHECK_THROWS_WITH(match_events(reference, reference, -1.0), Contains("time_tolerance = -1"));
  CHECK(match_events(reference, reference, 0.0).complete());
}

TEST_CASE("observed order: the fitted slope of log error against log h, and the order at each halving") {
  // e = 3 h^2 exactly: order 2 everywhere.
  const std::vector<double> h = {0.1, 0.05, 0.025, 0.0125};
  std::vector<double> e;
  for (double s : h) e.push_back(3.0 * s * s);
  const ObservedOrder second = observed_order(h, e);
  CHECK(second.fitted == Approx(2.0).epsilon(1e-12));
  REQUIRE(second.pairwise.size() == 3);
  for (double p : second.pairwise) CHECK(p == Approx(2.0).epsilon(1e-12));

  // First order whose constant changes once (a switch the coarsest step misses): the fit
  // averages, the pairwise orders show where.
  const std::vector<double> erratic = {0.4, 0.05, 0.025, 0.0125};
  const ObservedOrder mixed = observed_order(h, erratic);
  CHECK(mixed.pairwise[0] == Approx(3.0).epsilon(1e-12));
  CHECK(mixed.pairwise[1] == Approx(1.0).epsilon(1e-12));
  CHECK(mixed.pairwise[2] == Approx(1.0).epsilon(1e-12));
  CHECK(mixed.fitted > 1.5);
  CHECK(mixed.fitted < 2.5);

  // Steps that are not halvings: the pairwise order uses their ratio.
  CHECK(observed_order(std::vector<double>{0.3, 0.1}, std::vector<double>{0.09, 0.01}).pairwise[0] == Approx(2.0).epsilon(1e-12));

  CHECK_THROWS_WITH(observed_order(h, std::vector<double>{1.0, 0.5, 0.0, 0.1}), Contains("point 2) is 0"));
  CHECK_THROWS_WITH(observed_order(h, std::vector<double>{1.0, std::nan(""), 0.2, 0.1}), Contains("point 1) is nan"));
  CHECK_THROWS_WITH(observed_order(std::vector<double>{0.1}, std::vector<double>{0.1}), Contains("at least 2"));
  CHECK_THROWS_WITH(observed_order(std::vector<double>{0.1, 0.1}, std::vector<double>{0.1, 0.2}), Contains("same step size"));
  CHECK_THROWS_WITH(observed_order(std::vector<double>{0.1, -0.1}, std::vector<double>{0.1, 0.2}), Contains("h = -0.1"));
}
