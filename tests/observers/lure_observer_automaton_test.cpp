// The Lur'e observer (10) event-driven: the rotor's stick/slip plant automaton drives the
// observer's own stick/slip automaton; the run agrees with the plant + observer inclusion by
// Moreau and keeps e'e under the certified bound. Unsupported maps are refused by name.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>

#include "hysim/core/arc_analysis.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_automaton.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using Catch::Contains;

TEST_CASE("observers: rotor plant and Lur'e observer event-driven agree with the Moreau inclusion and obey the bound",
          "[observers][lure][rotor][event-driven]") {
  const models::PaperRotor rotor = models::paper_rotor();
  const LureSystem plant = rotor.system();
  const auto friction = std::make_shared<const StribeckFriction>(rotor.friction());
  const LoopTransformation loop = loop_transform(LureInclusion{plant, DiagonalMap(friction)});
  const LureDesignOptions options = LureDesignOptions::for_inclusion(LureInclusion{plant, DiagonalMap(friction)});
  const LureObserverDesign designs[] = {design_lure_observer(plant, options),
                                        verify_lure_gains(plant, rotor.paper_L, rotor.paper_K, options)};
  const Vector u = Vector::Constant(1, rotor.input_voltage);
  for (const LureObserverDesign& d : designs) {
    REQUIRE(d.ok());
    const LureObserver observer(loop.inclusion, d.L, d.K);
    const HybridAutomaton plant_automaton = make_stick_slip_automaton(LureInclusion{plant, friction});
    const HybridAutomaton both = couple_lure_plant_and_observer(plant_automaton, observer).automaton;
    CHECK(both.mode_count() == 9);
    Vector z0(6);
    z0 << rotor.x0, rotor.xhat0;
    Context ctx = both.make_context(z0, 0.0, constant_input(u));  // each component's mode from its invariants
    CHECK(both.mode(ctx.mode()).name == "stick|slip+");
    EventDrivenOptions ed;
    ed.rtol = 1e-10;
    ed.atol = 1e-12;
    ed.output_interval = 1e-3;
    HybridArc arc;
    const double checkpoints[] = {0.5, 1.0, 2.0};
    // The same pair as one l = 2 inclusion by Moreau, fine.
    const LurePlantAndObserver joint = plant_and_observer(observer);
    MoreauOptions mo;
    mo.h = 1e-5;
    MoreauStepper stepper(joint.inclusion, mo);
    MoreauState z = make_moreau_state(joint.inclusion, z0, 0.0, constant_input(u));
    HybridArc moreau_arc;
    for (const double t : checkpoints) {
      ed.t_end = t;
      const EventDrivenSummary run = simulate_event_driven(both, ctx, ed, arc);
      INFO(run.brief_report());
      REQUIRE(run.ok());
      REQUIRE(stepper.advance_to(t, z, moreau_arc).ok());
      moreau_arc.clear();
      const double gap = (ctx.state() - z.x).cwiseAbs().maxCoeff();
      INFO((d.verification ? "paper gains" : "designed gains") << ", t = " << t << ": event-driven vs Moreau (h = 1e-5) "
                                                               << gap);
      CHECK(gap < 2e-3);  // the stated tolerance: the Moreau run's O(h) error (measured up to 1.04e-3)
    }
    ed.t_end = 10.0;
    REQUIRE(simulate_event_driven(both, ctx, ed, arc).ok());
    const double e0 = (rotor.x0 - rotor.xhat0).squaredNorm();
    double worst = 0.0;
    for (std::size_t i = 0; i < arc.size(); ++i) {
      const Vector e = arc.state(i).head(3) - arc.state(i).tail(3);
      worst = std::max(worst, e.squaredNorm() / (d.bound.squared_error_bound(e0, arc.time(i)) + 1e-20 * e0));
    }
    const long plant_switches = component_switches(arc, 0, '|'), observer_switches = component_switches(arc, 1, '|');
    INFO("max e'e / bound (rate alpha = " << d.bound.rate << ") = " << worst << "; e'e(10) = "
                                          << (ctx.state().head(3) - ctx.state().tail(3)).squaredNorm() << "; switches plant "
                                          << plant_switches << ", observer " << observer_switches);
    CHECK(worst <= 1.0);
    CHECK(plant_switches > 4);    // stick-slip cycles
    CHECK(observer_switches > 4);  // the observer's own stick/slip is exercised
  }
}

TEST_CASE("observers: the observer automaton's initial mode follows from its invariants by the plant's rule",
          "[observers][lure][initial_mode]") {
  // The rule (stick_slip_automaton.hpp): v_hat above s -> slip+, below -> slip-; on s, stick if
  // w_req = ((H - K C) xhat'_free + K ydot) / ((H - K C) G) lies in rho(s), else the side it pushes to.
  LureSystem s;
  s.A = (Matrix(2, 2) << 0.0, 1.0, -1.0, -0.1).finished();
  s.B = (Matrix(2, 1) << 0.0, 1.0).finished();
  s.C = (Matrix(1, 2) << 1.0, 0.0).finished();
  s.G = (Matrix(2, 1) << 0.0, 1.0).finished();
  s.H = (Matrix(1, 2) << 0.0, 1.0).finished();
  const Matrix L = (Matrix(2, 1) << 1.0, 1.0).finished(), K = Matrix::Constant(1, 1, 0.5);
  const auto relay = std::make_shared<const SignMap>(-0.5, 1.5);
  const LureObserver observer(LureInclusion{s, DiagonalMap(relay)}, L, K);
  const HybridAutomaton automaton = lure_observer_automaton(observer);
  const LureSystem o = observer.observer_inclusion().system;
  const double u = 0.3, ydot = -0.4;
  auto rule = [&](const Vector& xhat, double y) -> std::string {
    const Vector uy = (Vector(2) << u, y).finished();
    const double v = (o.H * xhat + o.D * uy)(0);
    if (v > 0.0) return "slip+";
    if (v < 0.0) return "slip-";
    const double w = ((o.H * (o.A * xhat + o.B * uy))(0) + K(0, 0) * ydot) / (o.H * o.G)(0, 0);
    return w > relay->upper() ? "slip+" : w < relay->lower() ? "slip-" : "stick";
  };
  std::set<std::string> seen;  // xhat1 = 0.5: w_req = -0.6 < -0.5 only with the K ydot term
  // v_hat = -0.5 xhat1 + xhat2 + 0.5 y: xhat2 = 0.5 (xhat1 - y) puts it on s, and xhat1 moves w_req.
  for (const double xhat1 : {-3.0, -1.0, 0.0, 0.25, 0.5, 0.75, 1.25, 3.0})  // w_req = 0.3 - 1.8 xhat1
    for (const double offset : {-0.2, 0.0, 0.2}) {
      const double y = 0.25;
      const Vector xhat = (Vector(2) << xhat1, 0.5 * (xhat1 - y) + offset).finished();
      // y(t) moves at the ydot the input carries, as the plant's output does in a coupled run
      // (a constant y with ydot != 0 would drive v_hat off s in stick).
      const InputSignal input = [u, y, ydot](double t, VectorRef in) { in << u, y + ydot * t, ydot; };
      const std::string expected = rule(xhat, y);
      INFO("xhat = (" << xhat[0] << ", " << xhat[1] << ")");
      const Context ctx = automaton.make_context(xhat, 0.0, input);
      CHECK(automaton.mode(ctx.mode()).name == expected);
      if (offset == 0.0) seen.insert(expected);
    }
  CHECK(seen == std::set<std::string>{"slip+", "stick", "slip-"});  // every start on s is exercised
  // A start named stick off v_hat = s is refused by the invariant.
  CHECK_THROWS_WITH(automaton.make_context("stick", (Vector(2) << 0.0, 1.0).finished(), 0.0,
                                           constant_input((Vector(3) << u, 0.25, ydot).finished())),
                    Contains("stick"));
}

TEST_CASE("observers: the event-driven Lur'e observer refuses maps it cannot represent, and accepts single-valued ones",
          "[observers][lure][errors]") {
  LureSystem s;
  s.A = (Matrix(2, 2) << 0.0, 1.0, -1.0, -0.1).finished();
  s.B = (Matrix(2, 1) << 0.0, 1.0).finished();
  s.C = (Matrix(1, 2) << 1.0, 0.0).finished();
  s.G = (Matrix(2, 1) << 0.0, 1.0).finished();
  s.H = (Matrix(1, 2) << 0.0, 1.0).finished();
  const Matrix L = (Matrix(2, 1) << 1.0, 1.0).finished();
  const HybridAutomaton smooth = lure_observer_automaton(LureObserver(LureInclusion{s, DiagonalMap(Saturation(2.0, 1.0))}, L, Matrix::Zero(1, 1)));
  CHECK(smooth.mode_names() == std::vector<std::string>{"observer"});
  CHECK(smooth.input_dim() == 3);  // (u, y, ydot)
  CHECK_THROWS_WITH(lure_observer_automaton(LureObserver(LureInclusion{s, DiagonalMap(IntervalNormalCone(0.0, kInfinity))}, L, Matrix::Zero(1, 1))),
                    Contains("unbounded"));
  LureSystem two = s;
  two.G = Matrix::Identity(2, 2);
  two.H = Matrix::Identity(2, 2);
  CHECK_THROWS_WITH(lure_observer_automaton(LureObserver(LureInclusion{two, DiagonalMap::product(SignMap(), SignMap())}, L, Matrix::Zero(2, 1))),
                    Contains("l = 2") && Contains("Moreau"));
  // K = 1 makes (H - K C) G = 1 still; K chosen so that (H - K C) G <= 0 needs a G with a C part.
  LureSystem tilted = s;
  tilted.G = (Matrix(2, 1) << 1.0, -0.5).finished();
  CHECK_THROWS_WITH(lure_observer_automaton(LureObserver(LureInclusion{tilted, DiagonalMap(SignMap())}, L, Matrix::Constant(1, 1, 1.0))),
                    Contains("(H - K C) G = -1.5"));
  CHECK_THROWS_WITH(couple_lure_plant_and_observer(smooth, LureObserver(LureInclusion{s, DiagonalMap(SignMap())}, L, Matrix::Zero(1, 1))),
                    Contains("the observer needs n = 2 and p = 1"));
}
