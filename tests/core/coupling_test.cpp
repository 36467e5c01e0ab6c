// Coupled components: a bimodal PWL plant and its switched observer form a 4-mode product whose
// modes are the 4 modes of the error dynamics (eq. 3 of Doris et al. 2008).
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <set>
#include <string_view>

#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "../support/one_sided_oscillator.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

using test::one_sided_oscillator;

CoupledAutomaton plant_and_observer(const BimodalPwlSystem& s, const Matrix& L) {
  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(s))});
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(PwlSystem::from(s), {L, L}),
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
  const CoupledAutomaton pair = plant_and_observer(s, L);
  const HybridAutomaton& coupled = pair.automaton;
  REQUIRE(coupled.mode_count() == 4);
  CHECK(coupled.mode_names() == std::vector<std::string>{"mode1|mode1", "mode1|mode2", "mode2|mode1", "mode2|mode2"});
  CHECK(coupled.transition_count() == 8);
  CHECK(coupled.state_dim() == 4);
  CHECK(split_product_mode("mode2|mode1") == std::vector<std::string>{"mode2", "mode1"});

  // The plant starts in mode1 (x_1 < 0), the observer in mode2 (xhat_1 > 0): the product mode
  // follows from the component blocks.
  Vector x0(4);
  x0 << -0.5, 0.0, 1.0, 0.0;
  Context ctx = coupled.make_context(x0, 0.0, [](double t, VectorRef u) { u[0] = 2.0 * std::sin(1.5 * t); });
  CHECK(coupled.mode(ctx.mode()).name == "mode1|mode2");
  CHECK(pair.layout.component_mode_name(ctx.mode(), "plant") == "mode1");
  CHECK(pair.layout.component_mode_name(ctx.mode(), "observer") == "mode2");
  EventDrivenOptions opt;
  opt.t_end = 30.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  HybridArc arc;
  const auto summary = simulate_event_driven(coupled, ctx, opt, arc);
  REQUIRE(summary.ok());
  CHECK(summary.jacobian_used);  // composed from the components' Jacobians, no difference quotients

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

  const Vector e0 = pair.layout.state(x0, "plant") - pair.layout.state(x0, "observer");
  const Vector e = pair.layout.state(ctx.state(), "plant") - pair.layout.state(ctx.state(), "observer");
  INFO("|e(0)| = " << e0.norm() << ", |e(30)| = " << e.norm());
  CHECK(e.norm() < 1e-4 * e0.norm());
}

TEST_CASE("coupling errors say which component is at fault") {
  const BimodalPwlSystem s = one_sided_oscillator();
  const Matrix L = (Matrix(2, 1) << 2.0, 1.0).finished();
  SECTION("an unwired input of the wrong size") {
    std::vector<Component> parts;
    parts.push_back({.name = "observer", .automaton = pwl_observer_automaton(PwlSystem::from(s), {L, L})});
    CHECK_THROWS_WITH(couple(std::move(parts), 1), Contains("component 'observer' has 2 inputs but no input wiring"));
  }
  SECTION("duplicate names") {
    std::vector<Component> parts;
    parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(s))});
    parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(s))});
    CHECK_THROWS_WITH(couple(std::move(parts), 1), Contains("duplicate component name 'plant'"));
  }
  SECTION("reading a later component's output is an algebraic loop") {
    std::vector<Component> parts;
    parts.push_back({.name = "observer",
                     .automaton = pwl_observer_automaton(PwlSystem::from(s), {L, L}),
                     .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
                       uo[0] = u[0];
                       uo[1] = y[1][0];
                     }});
    parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(s))});
    const HybridAutomaton coupled = couple(std::move(parts), 1).automaton;
    // The first evaluation of the wiring (the invariant check of make_context) finds the loop.
    CHECK_THROWS_WITH(coupled.make_context(coupled.mode_names()[0], Vector::Zero(4)),
                      Contains("component 'observer' reads the output of component #1 'plant'"));
  }
  SECTION("a component name containing the event-label separator") {
    std::vector<Component> parts;
    parts.push_back({.name = "plant.v2", .automaton = to_hybrid_automaton(PwlSystem::from(s))});
    CHECK_THROWS_WITH(couple(std::move(parts), 1), Contains("component name 'plant.v2' contains '.'"));
  }
  SECTION("a mode name containing the product separator") {
    HybridAutomaton::Builder b(1);
    b.add_mode({.name = "a|b", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 0.0; }});
    std::vector<Component> parts;
    parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(s))});
    parts.push_back({.name = "odd", .automaton = b.build()});
    CHECK_THROWS_WITH(couple(std::move(parts), 1), Contains("mode 'a|b' of component 'odd' contains '|'"));
  }
  SECTION("gains of the wrong size") {
    CHECK_THROWS_WITH(pwl_observer_automaton(PwlSystem::from(s), {Matrix::Zero(3, 1), L}), Contains("L1 is 3x1 but must be 2x1"));
  }
}

TEST_CASE("the product Jacobian is the components' Jacobians plus the wiring terms") {
  const BimodalPwlSystem s = one_sided_oscillator();
  const Matrix L = (Matrix(2, 1) << 2.0, 1.0).finished();
  const CoupledAutomaton pair = plant_and_observer(s, L);
  // Closed form: the plant block is A_i, the observer block A_j - L C, and the observer sees the
  // plant through y = C x: d(xhat')/dx = L C.
  for (const auto& [plant_mode, observer_mode] : {std::pair{0, 1}, std::pair{1, 0}}) {
    const ModeId q = pair.layout.product_mode({ModeId(plant_mode), ModeId(observer_mode)});
    CHECK(pair.layout.component_mode(q, 0) == ModeId(plant_mode));
    CHECK(pair.layout.component_mode(q, 1) == ModeId(observer_mode));
    const Mode& mode = pair.automaton.mode(q);
    REQUIRE(mode.jacobian);
    Matrix expected = Matrix::Zero(4, 4);
    expected.topLeftCorner(2, 2) = plant_mode == 0 ? s.A1 : s.A2;
    expected.bottomRightCorner(2, 2) = (observer_mode == 0 ? s.A1 : s.A2) - L * s.C;
    expected.bottomLeftCorner(2, 2) = L * s.C;
    Matrix J(4, 4);
    const Vector x = (Vector(4) << 0.3, -1.2, 0.7, 2.5).finished();
    mode.jacobian(0.0, x, Vector::Constant(1, 0.4), J);
    INFO("J =\n" << J << "\nexpected\n" << expected);
    CHECK((J - expected).cwiseAbs().maxCoeff() < 1e-7);  // the wiring block is a forward difference
    CHECK((J.topLeftCorner(2, 2) - expected.topLeftCorner(2, 2)).cwiseAbs().maxCoeff() == 0.0);  // exact blocks
    CHECK((J.bottomRightCorner(2, 2) - expected.bottomRightCorner(2, 2)).cwiseAbs().maxCoeff() == 0.0);
    CHECK(J.topRightCorner(2, 2).cwiseAbs().maxCoeff() == 0.0);  // the plant does not see the observer
  }
}

TEST_CASE("the coupling layout names the components' blocks and modes") {
  const BimodalPwlSystem s = one_sided_oscillator();
  const CoupledAutomaton pair = plant_and_observer(s, (Matrix(2, 1) << 2.0, 1.0).finished());
  const CouplingLayout& layout = pair.layout;
  CHECK(layout.component_count() == 2);
  CHECK(layout.index("observer") == 1);
  CHECK(layout.state_offset(1) == 2);
  CHECK(layout.state_dim(1) == 2);
  Vector x = (Vector(4) << 1.0, 2.0, 3.0, 4.0).finished();
  CHECK(layout.state(x, "observer")(0) == 3.0);
  layout.state(x, "plant") << 5.0, 6.0;
  CHECK(x(0) == 5.0);
  CHECK(x(1) == 6.0);
  for (ModeId q = 0; q < pair.automaton.mode_count(); ++q) {
    const auto parts = split_product_mode(pair.automaton.mode(q).name);
    CHECK(layout.component_mode_name(q, "plant") == parts[0]);
    CHECK(layout.component_mode_name(q, "observer") == parts[1]);
  }
  for (ModeId q = 0; q < pair.automaton.mode_count(); ++q) {
    const std::string plant_mode = layout.component_mode_name(q, "plant");
    const std::string observer_mode = layout.component_mode_name(q, "observer");
    const std::string_view names[] = {plant_mode, observer_mode};
    CHECK(product_mode_name(names) == pair.automaton.mode(q).name);
  }
  // Every transition of the product is labelled by the layout, and the label names its component.
  for (TransitionId t = 0; t < pair.automaton.transition_count(); ++t) {
    const std::string& label = pair.automaton.transition(t).name;
    const std::optional<std::size_t> who = layout.component_of_event_label(label);
    REQUIRE(who.has_value());
    CHECK(label == layout.event_label(*who, label.substr(label.find('.') + 1)));
  }
  CHECK(layout.component_of_event_label("observer.enter_mode2") == std::optional<std::size_t>(1));
  CHECK_FALSE(layout.component_of_event_label("estimator.enter_mode2").has_value());
  CHECK_FALSE(layout.component_of_event_label("enter_mode2").has_value());
  CHECK_THROWS_WITH(layout.index("estimator"), Contains("no component 'estimator'") && Contains("'plant', 'observer'"));
  CHECK_THROWS_WITH(layout.state(Vector(3), "plant"), Contains("3 entries"));
  CHECK_THROWS_AS(layout.component_mode(4, 0), ArgumentError);
  CHECK_THROWS_AS(layout.product_mode({0, 2}), ArgumentError);
}
