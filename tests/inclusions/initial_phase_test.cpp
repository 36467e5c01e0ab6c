// One initial-phase rule for every paradigm: on a set-valued point a run starts stuck if the
// multiplier that would hold v there lies in the set, otherwise on the branch it pushes v into.
// ScalarSetValuedMap::initial_region states it; make_moreau_state, the contact solver's
// make_state and the stick/slip automaton's initial mode (from its invariants) must agree with it.
#include <catch2/catch.hpp>

#include <string>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

TEST_CASE("initial phase: the shared rule, make_moreau_state, the contact solver and the automaton agree at v = s",
          "[paradigms][initial_phase]") {
  // A Coulomb oscillator xddot = -x - rho(xdot) with an asymmetric static set rho(0) = [-0.5, 1.5]:
  // at xdot = 0 the multiplier that holds xdot = 0 is -x.
  LureSystem system{.A = (Matrix(2, 2) << 0.0, 1.0, -1.0, 0.0).finished(),
                    .B = Matrix::Zero(2, 0),
                    .C = Matrix::Identity(2, 2),
                    .G = (Matrix(2, 1) << 0.0, 1.0).finished(),
                    .H = (Matrix(1, 2) << 0.0, 1.0).finished()};
  const auto sign = std::make_shared<const SignMap>(-0.5, 1.5);
  const DiagonalMap rho(sign);
  const HybridAutomaton automaton = make_stick_slip_automaton(LureInclusion{system, sign});
  const ContactEventDriven contacts(LureInclusion{system, rho}, EventDrivenOptions{});
  struct Case {
    double x;         // position; the required multiplier is -x
    int region;       // the region the rule must give
    const char* mode;  // the automaton's mode
  };
  const Case cases[] = {{-0.2, 1, "stick"}, {0.4, 1, "stick"},    // required inside [-0.5, 1.5]
                        {-2.0, 2, "slip+"},                       // required 2 > 1.5: v is pushed up
                        {1.0, 0, "slip-"}};                       // required -1 < -0.5: v is pushed down
  for (const Case& c : cases) {
    INFO("x = " << c.x << ", required multiplier " << -c.x);
    const Vector x0 = (Vector(2) << c.x, 0.0).finished();
    CHECK(sign->initial_region(0.0, -c.x) == c.region);
    CHECK(sign->region_name(c.region) == c.mode);
    const MoreauState moreau = make_moreau_state(LureInclusion{system, rho}, x0);
    CHECK(moreau.regions[0] == c.region);
    const ContactState contact = contacts.make_state(x0);
    CHECK(contact.regions[0] == c.region);
    CHECK(automaton.mode(automaton.initial_mode(0.0, x0)).name == c.mode);
  }
  // Off the point the rule is the region of v, whatever the multiplier.
  CHECK(sign->initial_region(0.3, 100.0) == 2);
  CHECK(sign->initial_region(-0.3, -100.0) == 0);
  CHECK(sign->phase_region(1, 1.5) == 1);  // the set's ends belong to it
  CHECK(sign->phase_region(1, -0.5) == 1);
  CHECK_THROWS_AS(sign->phase_region(3, 0.0), ArgumentError);
  CHECK_THROWS_WITH(sign->phase_region(-1, 0.0), Catch::Contains("region -1") && Catch::Contains("[0, 3)"));
}
