// Figures read off an arc: mode durations, event counts by component, settling time, the last
// stick-slip cycle. The arcs are written by hand so every expected figure is known exactly.
#include <catch2/catch.hpp>
#include <cmath>

#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/errors.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

// A run of a 2-component product: a|x on [0, 1), jump (plant.go) to b|x on [1, 3), jump
// (observer.go) to b|y on [3, 3.5].
HybridArc product_arc() {
  HybridArc arc({"a|x", "a|y", "b|x", "b|y"}, 1);
  const Vector x = Vector::Zero(1);
  arc.add_sample(0.0, 0, 0, x);
  arc.add_sample(0.5, 0, 0, x);
  arc.add_sample(1.0, 0, 0, x);
  arc.add_event(1.0, 0, 0, 2, arc.add_label("plant.go"), x, x);
  arc.add_sample(1.0, 1, 2, x);
  arc.add_sample(3.0, 1, 2, x);
  arc.add_event(3.0, 1, 2, 3, arc.add_label("observer.go"), x, x);
  arc.add_sample(3.0, 2, 3, x);
  arc.add_sample(3.5, 2, 3, x);
  return arc;
}

}  // namespace

TEST_CASE("mode durations add the flows of each mode and nothing for jumps") {
  const HybridArc arc = product_arc();
  const auto d = mode_durations(arc);
  CHECK(d.size() == 3);
  CHECK(d.at("a|x") == 1.0);
  CHECK(d.at("b|x") == 2.0);
  CHECK(d.at("b|y") == 0.5);
  CHECK(d.count("a|y") == 0);
  const auto plant = component_mode_durations(arc, 0);
  CHECK(plant.at("a") == 1.0);
  CHECK(plant.at("b") == 2.5);
  const auto observer = component_mode_durations(arc, 1);
  CHECK(observer.at("x") == 3.0);
  CHECK(observer.at("y") == 0.5);
  CHECK_THROWS_AS(component_mode_durations(arc, 2), ArgumentError);
  CHECK_THROWS_AS(mode_durations(HybridArc({"a"}, 1)), ArgumentError);
}

TEST_CASE("events are counted by the component prefix of their labels") {
  const HybridArc arc = product_arc();
  CHECK(count_events(arc, "plant.") == 1);
  CHECK(count_events(arc, "observer.") == 1);
  CHECK(count_events(arc, "") == 2);
  CHECK(count_events(arc, "controller.") == 0);
}

TEST_CASE("settling time: the last time |e| exceeds the fraction of its peak") {
  // e(t) = exp(-t) cos(20 t) sampled finely: the last exceedance of 1 % lies just below ln(100).
  std::vector<double> t, e;
  for (int k = 0; k <= 100000; ++k) {
    t.push_back(1e-4 * k);
    e.push_back(std::exp(-t.back()) * std::cos(20.0 * t.back()));
  }
  const double ts = settling_time(t, e, 0.01);
  CHECK(ts < std::log(100.0));
  CHECK(ts > std::log(100.0) - M_PI / 20.0);  // within one half-period of the envelope's crossing
  double after = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] > ts) after = std::max(after, std::abs(e[k]));
  CHECK(after <= 0.01);
  // Bad input is refused, not answered.
  CHECK_THROWS_WITH(settling_time(std::vector<double>{0.0, 1.0}, std::vector<double>{1.0}, 0.01),
                    Contains("2 times and 1 values"));
  CHECK_THROWS_WITH(settling_time(t, e, 1.5), Contains("fraction"));
  std::vector<double> bad = e;
  bad[10] = std::nan("");
  CHECK_THROWS_WITH(settling_time(t, bad, 0.01), Contains("not finite"));
}

TEST_CASE("the last complete stick-slip cycle: period between stick entries, duration of the stick") {
  // stick on [0, 1) (the initial phase, not entered), slip, stick [2, 2.5], slip, stick [4, 4.7],
  // slip, stick [6, end=6.2] still stuck at the end.
  HybridArc arc({"slip+", "stick", "slip-"}, 1);
  const Vector x = Vector::Zero(1);
  int j = 0;
  auto flow = [&](double a, double b, ModeId q) {
    arc.add_sample(a, j, q, x);
    arc.add_sample(b, j, q, x);
  };
  auto jump = [&](double t, ModeId from, ModeId to) {
    arc.add_event(t, j, from, to, arc.add_label("x"), x, x);
    ++j;
  };
  flow(0.0, 1.0, 1);
  jump(1.0, 1, 0);
  flow(1.0, 2.0, 0);
  jump(2.0, 0, 1);
  flow(2.0, 2.5, 1);
  jump(2.5, 1, 0);
  flow(2.5, 4.0, 0);
  jump(4.0, 0, 1);
  flow(4.0, 4.7, 1);
  jump(4.7, 1, 2);
  flow(4.7, 6.0, 2);
  jump(6.0, 2, 1);
  flow(6.0, 6.2, 1);
  const StickSlipCycle c = last_stick_slip_cycle(arc, "stick");
  REQUIRE(c.complete);
  CHECK(c.cycle_start_s == 4.0);
  CHECK(c.period_s == Approx(2.0).margin(1e-15));
  CHECK(c.stick_duration_s == Approx(0.7).margin(1e-15));
  CHECK(c.stick_entries == std::vector<double>{0.0, 2.0, 4.0, 6.0});
  CHECK(c.stick_exits == std::vector<double>{1.0, 2.5, 4.7});
  const auto phases = stick_intervals(arc, "stick");
  REQUIRE(phases.size() == 4);
  CHECK_FALSE(phases.back().closed);
  CHECK(phases.back().exit == 6.2);

  SECTION("one entered stick phase is not a cycle") {
    HybridArc short_arc({"slip+", "stick"}, 1);
    short_arc.add_sample(0.0, 0, 0, x);
    short_arc.add_sample(1.0, 0, 0, x);
    short_arc.add_event(1.0, 0, 0, 1, short_arc.add_label("x"), x, x);
    short_arc.add_sample(1.0, 1, 1, x);
    short_arc.add_sample(2.0, 1, 1, x);
    CHECK_FALSE(last_stick_slip_cycle(short_arc, "stick").complete);
  }
}
