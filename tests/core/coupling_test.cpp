// Coupled components: a bimodal PWL plant and its switched observer form a 4-mode product whose
// modes are the 4 modes of the error dynamics (eq. 3 of Doris et al. 2008).
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

// A one-sided spring: stiffer when H^T x <= 0, like the paper's beam in miniature.
BimodalPwlSystem one_sided_oscillator() {
  BimodalPwlSystem s;
  s.A1 = (Matrix(2, 2) << 0.0, 1.0, -4.0, -0.2).finished();
  s.A2 = (Matrix(2, 2) << 0.0, 1.0, -1.0, -0.2).finished();
  s.B = (Matrix(2, 1) << 0.0, 1.0).finished();
  s.C = (Matrix(1, 2) << 1.0, 0.0).finished();
  s.H = (Vector(2) << 1.0, 0.0).finished();
  return s;
}

HybridAutomaton plant_and_observer(const BimodalPwlSystem& s, const Matrix& L) {
  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(s)});
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(s, L, L),
                   .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
                     uo[0] = u[0];
                     uo[1] = y[0][0];
                   }});
  return couple(std::move(parts), /*external_input_dim=*/1);
}

}  // namespace

TEST_CASE("a discontinuous PWL vector field is refused") {
  BimodalPwlSystem s = one_sided_oscillator();
  s.A2(1, 1) = -0.5;  // changes the damping across the plane: not of the form d H^T
  CHECK_THROWS_WITH(s.validate(), Contains("discontinuous across ker H^T"));
}

TEST_CASE("plant and observer coupled: 4 product modes, both components' switches logged, error decays") {
  const BimodalPwlSystem s = one_sided_oscillator();
  const Matrix L = (Matrix(2, 1) << 2.0, 1.0).finished();
  const HybridAutomaton coupled = plant_and_observer(s, L);
  REQUIRE(coupled.mode_count() == 4);
  CHECK(coupled.mode_names() == std::vector<std::string>{"mode1|mode1", "mode1|mode2", "mode2|mode1", "mode2|mode2"});
  CHECK(coupled.transition_count() == 8);
  CHECK(coupled.state_dim() == 4);
  CHECK(split_product_mode("mode2|mode1") == std::vector<std::string>{"mode2", "mode1"});

  // Plant at rest at the origin is in mode1; the observer starts in mode2 (xhat_1 > 0).
  Vector x0(4);
  x0 << -0.5, 0.0, 1.0, 0.0;
  Context ctx = coupled.make_context("mode1|mode2", x0);
  ctx.set_input([](double t, VectorRef u) { u[0] = 2.0 * std::sin(1.5 * t); });
  EventDrivenOptions opt;
  opt.t_end = 30.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  HybridArc arc;
  const auto summary = simulate_event_driven(coupled, ctx, opt, arc);
  REQUIRE(summary.ok());

  std::set<std::string> labels, visited;
  for (std::size_t k = 0; k < arc.events().size(); ++k) {
    labels.insert(arc.event_label(k));
    visited.insert(arc.mode_names()[arc.events()[k].to]);
  }
  CHECK(labels.count("plant.enter_mode2") == 1);
  CHECK(labels.count("plant.enter_mode1") == 1);
  CHECK(labels.count("observer.enter_mode2") == 1);
  CHECK(labels.count("observer.enter_mode1") == 1);
  CHECK(visited.size() == 4);  // all four modes of the error dynamics

  const Vector e0 = x0.head(2) - x0.tail(2);
  const Vector e = ctx.state().head(2) - ctx.state().tail(2);
  INFO("|e(0)| = " << e0.norm() << ", |e(30)| = " << e.norm());
  CHECK(e.norm() < 1e-4 * e0.norm());
}

TEST_CASE("coupling errors say which component is at fault") {
  const BimodalPwlSystem s = one_sided_oscillator();
  const Matrix L = (Matrix(2, 1) << 2.0, 1.0).finished();
  SECTION("an unwired input of the wrong size") {
    std::vector<Component> parts;
    parts.push_back({.name = "observer", .automaton = pwl_observer_automaton(s, L, L)});
    CHECK_THROWS_WITH(couple(std::move(parts), 1), Contains("component 'observer' has 2 inputs but no input wiring"));
  }
  SECTION("duplicate names") {
    std::vector<Component> parts;
    parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(s)});
    parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(s)});
    CHECK_THROWS_WITH(couple(std::move(parts), 1), Contains("duplicate component name 'plant'"));
  }
  SECTION("reading a later component's output is an algebraic loop") {
    std::vector<Component> parts;
    parts.push_back({.name = "observer",
                     .automaton = pwl_observer_automaton(s, L, L),
                     .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
                       uo[0] = u[0];
                       uo[1] = y[1][0];
                     }});
    parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(s)});
    const auto coupled = couple(std::move(parts), 1);
    auto ctx = coupled.make_context(coupled.mode_names()[0], Vector::Zero(4));
    HybridArc arc;
    CHECK_THROWS_WITH(simulate_event_driven(coupled, ctx, EventDrivenOptions{}, arc),
                      Contains("component 'observer' reads the output of component #1 'plant'"));
  }
  SECTION("gains of the wrong size") {
    CHECK_THROWS_WITH(pwl_observer_automaton(s, Matrix::Zero(3, 1), L), Contains("L1 is 3x1 but must be 2x1"));
  }
}
