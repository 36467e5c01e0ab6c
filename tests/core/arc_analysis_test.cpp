// Figures read off an arc: mode durations, event counts by label and by component, settling
// times, the last stick-slip cycle. The arcs are written by hand so every expected figure is known exactly.
#include <catch2/catch.hpp>
#include <cmath>

#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"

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

TEST_CASE("an arc's samples are found by time, and its events and modes read by name and time") {
  const HybridArc arc = product_arc();
  CHECK(arc.sample_at(0.0) == 0);
  CHECK(arc.sample_at(0.7) == 1);
  CHECK(arc.sample_at(1.0) == 3);  // at a jump time: the sample after the jump
  CHECK(arc.mode_name(arc.sample_at(1.0)) == "b|x");
  CHECK(arc.mode_name(arc.sample_at(0.99)) == "a|x");
  CHECK(arc.sample_at(10.0) == arc.size() - 1);
  CHECK(arc.event_time(1) == 3.0);
  CHECK(arc.event_label(1) == "observer.go");
  CHECK_THROWS_WITH(arc.sample_at(-0.1), Contains("before the first sample"));
  CHECK_THROWS_WITH(arc.sample_at(std::nan("")), Contains("not finite"));
  CHECK_THROWS_WITH(HybridArc({"a"}, 1).sample_at(0.0), Contains("no samples"));
}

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

TEST_CASE("component switches count the events that change one component's mode") {
  HybridArc arc = product_arc();
  CHECK(component_switches(arc, 0) == 1);  // a -> b at t = 1
  CHECK(component_switches(arc, 1) == 1);  // x -> y at t = 3
  // A plant event that keeps the plant's mode (a self-loop) is counted by its label, not here.
  const Vector x = Vector::Zero(1);
  arc.add_event(3.5, 2, 3, 3, arc.add_label("plant.tick"), x, x);
  arc.add_sample(3.5, 3, 3, x);
  CHECK(count_events(arc, "plant.") == 2);
  CHECK(component_switches(arc, 0) == 1);
  // Phases of a Moreau run on a two-contact map are split at ','.
  HybridArc phases({"stick,slip+", "slip-,slip+", "slip-,stick"}, 1);
  phases.add_sample(0.0, 0, 0, x);
  phases.add_event(1.0, 0, 0, 1, phases.add_label("c0"), x, x);
  phases.add_event(2.0, 1, 1, 2, phases.add_label("c1"), x, x);
  CHECK(component_switches(phases, 0, ',') == 1);
  CHECK(component_switches(phases, 1, ',') == 1);
  CHECK_THROWS_WITH(component_switches(arc, 2), Contains("'a|x' has 2 components") && Contains("no component 2"));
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
  CHECK_THROWS_WITH(settling_time(std::vector<double>{}, std::vector<double>{}, 0.01), Contains("non-zero number"));
  // A diverged run does not look settled: a NaN or infinite sample is named, not skipped.
  std::vector<double> bad = e;
  bad[10] = std::nan("");
  CHECK_THROWS_WITH(settling_time(t, bad, 0.01), Contains("sample 10 (t = 0.001") && Contains("not finite"));
  bad[10] = e[10];
  bad.back() = INFINITY;
  CHECK_THROWS_WITH(settling_time(t, bad, 0.01), Contains("sample 100000 (t = 10") && Contains("not finite"));
  // A signal that never leaves the band settles at its first sample.
  CHECK(settling_time(std::vector<double>{2.0, 3.0, 4.0}, std::vector<double>{1.0, 0.0, 0.0}, 0.5) == 2.0);
  CHECK(settling_time(std::vector<double>{2.0, 3.0}, std::vector<double>{0.0, 0.0}, 0.5) == 2.0);
}

TEST_CASE("settling time to a band: for a noisy signal whose error never falls below its noise floor") {
  // e = 1 on [0, 1), then a noise floor alternating 0.2 and -0.3: relative to its peak (1 %) it
  // never settles, to the band 0.25 it settles at the last -0.3.
  std::vector<double> t, e;
  for (int k = 0; k <= 40; ++k) {
    t.push_back(0.05 * k);
    e.push_back(t.back() < 1.0 ? 1.0 : (k % 2 ? 0.2 : -0.3));
  }
  CHECK(settling_time(t, e, 0.01) == t.back());
  CHECK(settling_time_to_band(t, e, 0.25) == t[40]);
  CHECK(settling_time_to_band(t, e, 0.3) == t[19]);   // |e| = 0.3 is not above 0.3: the last 1
  CHECK(settling_time_to_band(t, e, 1.0) == t[0]);    // never above the band
  // settling_time is the band at the fraction of the peak.
  CHECK(settling_time(t, e, 0.25) == settling_time_to_band(t, e, 0.25));
  CHECK_THROWS_WITH(settling_time_to_band(t, e, -1.0), Contains("band = -1"));
  CHECK_THROWS_WITH(settling_time_to_band(t, e, NAN), Contains("band = nan"));
  std::vector<double> bad = e;
  bad[3] = std::nan("");
  CHECK_THROWS_WITH(settling_time_to_band(t, bad, 0.25), Contains("sample 3") && Contains("not finite"));
  std::vector<double> backwards = t;
  std::swap(backwards[4], backwards[5]);
  CHECK_THROWS_WITH(settling_time_to_band(backwards, e, 0.25), Contains("times decrease at sample 5"));
}

TEST_CASE("the last complete stick-slip cycle: period between stick entries, duration of the stick") {
  // stick on [0, 1) (the initial phase, not entered), slip, stick [2, 2.5], slip, stick [4, 4.7],
  // slip, stick [6, end=6.2] still stuck at the end.
  const SignMap coulomb(-1.0, 1.0);  // names its regions slip-, stick, slip+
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
  const StickSlipCycle c = last_stick_slip_cycle(arc, coulomb);
  REQUIRE(c.complete);
  CHECK(c.cycle_start_s == 4.0);
  CHECK(c.period_s == Approx(2.0).margin(1e-15));
  CHECK(c.stick_duration_s == Approx(0.7).margin(1e-15));
  CHECK(c.stick_entries == std::vector<double>{0.0, 2.0, 4.0, 6.0});
  CHECK(c.stick_exits == std::vector<double>{1.0, 2.5, 4.7});
  const auto phases = stick_intervals(arc, coulomb);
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
    CHECK_FALSE(last_stick_slip_cycle(short_arc, coulomb).complete);
  }
}

TEST_CASE("stick phases are the map's set-valued points, named by the map, and an arc of another map is refused") {
  // The normal cone of [-0.5, 0.5] has two set-valued points, which it names lower_contact and
  // upper_contact: both are stick phases. Keyed on the word "stick" they would vanish.
  const IntervalNormalCone zone(-0.5, 0.5);
  REQUIRE(zone.region_count() == 5);
  std::vector<std::string> names;
  for (int r = 0; r < zone.region_count(); ++r) names.push_back(zone.region_name(r));
  HybridArc arc(names, 1);
  const Vector x = Vector::Zero(1);
  // free [0, 1), lower_contact [1, 2], free (2, 3), upper_contact [3, 4].
  const std::vector<std::pair<ModeId, double>> visits = {{2, 1.0}, {1, 2.0}, {2, 3.0}, {3, 4.0}};
  double t = 0.0;
  int j = 0;
  for (std::size_t k = 0; k < visits.size(); ++k) {
    arc.add_sample(t, j, visits[k].first, x);
    arc.add_sample(visits[k].second, j, visits[k].first, x);
    t = visits[k].second;
    if (k + 1 < visits.size()) arc.add_event(t, j++, visits[k].first, visits[k + 1].first, arc.add_label("x"), x, x);
  }
  const auto phases = stick_intervals(arc, zone);
  REQUIRE(phases.size() == 2);
  CHECK(phases[0].entry == 1.0);
  CHECK(phases[0].exit == 2.0);
  CHECK(phases[0].closed);
  CHECK(phases[1].entry == 3.0);
  CHECK_FALSE(phases[1].closed);
  // The same arc read with a Coulomb law: its modes are no regions of it.
  CHECK_THROWS_WITH(stick_intervals(arc, SignMap(-1.0, 1.0)),
                    Contains("mode 'free'") && Contains("no region of this map") && Contains("slip-, stick, slip+"));
  // A product arc read at a component it does not have.
  HybridArc product({"stick|slip+"}, 1);
  product.add_sample(0.0, 0, 0, x);
  CHECK(stick_intervals(product, SignMap(-1.0, 1.0), 0, '|').size() == 1);
  CHECK(stick_intervals(product, SignMap(-1.0, 1.0), 1, '|').empty());
  CHECK_THROWS_WITH(stick_intervals(product, SignMap(-1.0, 1.0), 2, '|'), Contains("no component 2"));
}
