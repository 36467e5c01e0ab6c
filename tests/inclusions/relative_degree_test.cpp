// A relay acting on the third derivative of its switching variable (x''' = -sign(x)): H G = 0,
// relative degree three. The event-driven converters cannot represent it (there is no stick
// phase, only a sliding motion of higher order) and say so, pointing to time-stepping; the
// advice holds: the Moreau step matrix M = h H (I - h A)^-1 G = h^3 is positive and the
// stepper runs it.
#include <catch2/catch.hpp>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/moreau_step_problem.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/sticking_contacts.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

// x1' = x2, x2' = x3, x3' = -lambda, lambda in sign(x1).
LureSystem triple_integrator_relay() {
  Matrix A = Matrix::Zero(3, 3);
  A(0, 1) = 1.0;
  A(1, 2) = 1.0;
  return LureSystem{.A = A, .G = (Matrix(3, 1) << 0.0, 0.0, 1.0).finished(), .H = (Matrix(1, 3) << 1.0, 0.0, 0.0).finished()};
}

}  // namespace

TEST_CASE("relative degree above one: the event-driven converters refuse it and point to time-stepping", "[inclusions][errors]") {
  const LureSystem relay = triple_integrator_relay();
  const DiagonalMap sign(SignMap(-1.0, 1.0));
  CHECK_THROWS_WITH(make_stick_slip_automaton(LureInclusion{relay, sign}), Contains("make_stick_slip_automaton: component 0") &&
                                                              Contains("(H G)_00 = 0") &&
                                                              Contains("relative degree is above one") && Contains("MoreauStepper"));
  EventDrivenOptions options;
  options.t_end = 1.0;
  CHECK_THROWS_WITH(ContactEventDriven(LureInclusion{relay, sign}, options), Contains("ContactEventDriven: component 0") &&
                                                                Contains("(H G)_00 = 0") &&
                                                                Contains("relative degree is above one") && Contains("MoreauStepper"));

  // A component without a set-valued point needs no stick phase: a saturation on the same
  // relative-degree-three loop is a Lipschitz ODE and passes the check.
  CHECK_NOTHROW(require_sticking_contacts(LureInclusion{relay, Saturation(1.0, 1.0)}, "test"));

  // The advice holds: the step matrix is h^3 > 0 and the stepper runs the relay.
  const double h = 1e-3;
  const MoreauStepOperator op = make_moreau_step_operator(relay, h);
  CHECK(op.M(0, 0) == Approx(h * h * h).epsilon(1e-6));
  MoreauOptions moreau;
  moreau.h = h;
  MoreauStepper stepper(LureInclusion{relay, sign}, moreau);
  MoreauState state = make_moreau_state(LureInclusion{relay, sign}, (Vector(3) << 1.0, 0.0, 0.0).finished());
  HybridArc arc;
  const MoreauSummary run = stepper.advance_to(2.0, state, arc);
  CHECK(run.ok());
  CHECK(state.x.allFinite());
  CHECK(run.jumps > 0);  // x1 = 1 - t^3 / 6 reaches 0 at t = 6^(1/3) = 1.817 s: the relay switches
}
