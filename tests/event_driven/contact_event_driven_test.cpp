// The per-contact event-driven solver (ContactEventDriven): it reproduces the l = 1 stick/slip
// automaton event for event, agrees with Moreau time-stepping label for label on symmetric
// friction chains, runs 64 contacts without enumerating 3^64 phases, and refuses what it cannot do.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/forced_friction.hpp"
#include "hysim/models/belt_friction.hpp"
#include "hysim/models/friction_chain.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

struct Event {
  std::string label;
  double t;
};

std::vector<Event> events_of(const HybridArc& arc) {
  std::vector<Event> out;
  for (std::size_t e = 0; e < arc.events().size(); ++e) out.push_back({arc.event_label(e), arc.events()[e].time});
  return out;
}

std::string labels_text(const std::vector<Event>& events) {
  std::string s;
  for (const Event& e : events) s += e.label + "@" + std::to_string(e.t) + " ";
  return s;
}

EventDrivenOptions tight(double t_end) {
  EventDrivenOptions o;
  o.t_end = t_end;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.max_step = 0.01;  // a stuck contact's multiplier follows u(t) while x is still
  return o;
}

// The options of a contact run: the reference runs of simulate_event_driven keep their in-step
// guard checks; the per-contact solver compares roots at CVODE step ends only and refuses them.
EventDrivenOptions per_contact(EventDrivenOptions o) {
  o.interior_guard_checks = 0;
  return o;
}

template <class E, class F>
void require_throws(F f, std::initializer_list<const char*> parts) {
  try {
    f();
    FAIL("no exception");
  } catch (const E& e) {
    for (const char* part : parts) CHECK_THAT(std::string(e.what()), Catch::Contains(part));
  }
}

}  // namespace

TEST_CASE("l = 1 forced friction: the same events as the stick/slip automaton", "[contacts][event_driven]") {
  for (double Fc : {0.8, 0.4}) {
    INFO("Fc = " << Fc);
    const models::InclusionModel model = models::forced_friction_model({.Fc = Fc});
    const EventDrivenOptions options = tight(model.t_end);

    const HybridAutomaton automaton = models::stick_slip_automaton(model);
    Context ctx = automaton.make_context(model.x0, 0.0, model.input);
    HybridArc reference;
    REQUIRE(simulate_event_driven(automaton, ctx, options, reference).ok());

    ContactEventDriven solver(model.inclusion, per_contact(options));
    ContactState state = solver.make_state(model.x0, 0.0, model.input);
    REQUIRE(state.regions == std::vector<int>{1});  // at rest, |F(0)| < Fc: stuck
    HybridArc arc;
    const EventDrivenSummary summary = solver.run(state, arc);
    REQUIRE(summary.ok());

    const auto want = events_of(reference), got = events_of(arc);
    INFO("automaton: " << labels_text(want));
    INFO("contacts:  " << labels_text(got));
    REQUIRE(want.size() >= 6);
    REQUIRE(got.size() == want.size());
    for (std::size_t e = 0; e < want.size(); ++e) {
      CHECK(got[e].label == want[e].label);
      CHECK(got[e].t == Approx(want[e].t).margin(1e-7));
    }
    CHECK((state.x - ctx.state()).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(summary.jumps == static_cast<long>(want.size()));
    CHECK(summary.interior_crossings == 0);  // CVODE found every root: the safety net never fired
    CHECK(arc.mode_names().size() <= 3);
  }
}

namespace {

struct ChainRun {
  std::vector<Event> events;
  Vector x;
  EventDrivenSummary summary;
  long region_vectors = 0;
};

ChainRun contacts_run(const models::InclusionModel& chain, double t_end) {
  ContactEventDriven solver(chain.inclusion, per_contact(tight(t_end)));
  ContactState state = solver.make_state(chain.x0, 0.0, chain.input);
  HybridArc arc;
  ChainRun r;
  r.summary = solver.run(state, arc);
  r.events = events_of(arc);
  r.x = state.x;
  r.region_vectors = solver.stats().region_vectors_visited;
  return r;
}

ChainRun moreau_run(const models::InclusionModel& chain, double t_end, double h) {
  MoreauOptions o;
  o.h = h;
  o.t_end = t_end;
  o.record_every = 0;
  MoreauState state = make_moreau_state(chain.inclusion, chain.x0, 0.0, chain.input);
  HybridArc arc;
  const MoreauSummary s = simulate_moreau(chain.inclusion, state, o, arc);
  REQUIRE(s.ok());
  ChainRun r;
  r.events = events_of(arc);
  r.x = state.x;
  return r;
}

}  // namespace

// Moreau is first order: its trajectory, and with it every event time, is off by C h with C
// growing along the run (about 7 at t = 10 here). So the test asks for the same labels at two step
// sizes, event times within 2 h over the first two time units, and the differences (events and
// final state) shrinking with h as O(h).
TEST_CASE("Symmetric friction chains N = 3..8: the same events as Moreau, times converging as O(h)",
          "[contacts][event_driven][chain]") {
  const double h = 1e-4, t_end = 10.0;
  // Under the sanitizers (several times slower; memory errors show on any chain) the smallest
  // and a middle chain only: the Release run covers every N.
#ifdef HYSIM_SANITIZED
  const std::vector<int> chains = {3, 5};
#else
  const std::vector<int> chains = {3, 4, 5, 6, 7, 8};
#endif
  for (const int N : chains) {
    INFO("N = " << N);
    const models::InclusionModel chain = models::friction_chain_model({.N = N});
    const ChainRun ed = contacts_run(chain, t_end);
    REQUIRE(ed.summary.ok());
    REQUIRE(ed.events.size() >= static_cast<std::size_t>(2 * N));
    double worst[2] = {0.0, 0.0}, final_error[2] = {0.0, 0.0};
    for (int pass = 0; pass < 2; ++pass) {
      const double step = pass == 0 ? h : h / 4;
      const ChainRun mo = moreau_run(chain, t_end, step);
      INFO("h = " << step);
      INFO("event-driven: " << labels_text(ed.events));
      INFO("Moreau:       " << labels_text(mo.events));
      REQUIRE(ed.events.size() == mo.events.size());
      for (std::size_t e = 0; e < ed.events.size(); ++e) {
        CHECK(ed.events[e].label == mo.events[e].label);
        const double dt = std::abs(ed.events[e].t - mo.events[e].t);
        if (ed.events[e].t <= 2.0) CHECK(dt <= 2.0 * step);
        worst[pass] = std::max(worst[pass], dt);
      }
      final_error[pass] = (ed.x - mo.x).cwiseAbs().maxCoeff();
    }
    INFO("largest event time difference " << worst[0] << " at h, " << worst[1] << " at h/4; final state "
                                           << final_error[0] << ", " << final_error[1]);
    CHECK(worst[0] <= 10.0 * h);
    CHECK(worst[1] <= 0.35 * worst[0]);
    CHECK(final_error[0] < 1e-2);
    CHECK(final_error[1] <= 0.35 * final_error[0]);
  }
}

TEST_CASE("A chain of 64 contacts runs without enumerating its 3^64 phases", "[contacts][event_driven][chain64]") {
  const models::InclusionModel chain = models::friction_chain_model({.N = 64});
  ContactEventDriven solver(chain.inclusion, per_contact(tight(10.0)));
  ContactState state = solver.make_state(chain.x0, 0.0, chain.input);
  HybridArc arc;
  const EventDrivenSummary summary = solver.run(state, arc);
  INFO(summary.brief_report() << "; " << solver.stats().region_vectors_visited << " region vectors");
  REQUIRE(summary.ok());
  CHECK(summary.jumps >= 20);
  CHECK(summary.interior_crossings == 0);
  // One region vector per event at most, plus the initial one: nothing was enumerated.
  CHECK(solver.stats().region_vectors_visited <= summary.jumps + 1);
  CHECK(arc.mode_names().size() == static_cast<std::size_t>(solver.stats().region_vectors_visited));
  // Stuck contacts hold their velocity at exactly the point (the projection at the stick event):
  // at the end, and right after every stick event of the run.
  int stuck_at_end = 0;
  for (int i = 0; i < 64; ++i)
    if (state.regions[static_cast<std::size_t>(i)] == 1) {
      ++stuck_at_end;
      CHECK(std::abs(state.x[64 + i]) < 1e-12);
    }
  int stick_events = 0;
  for (std::size_t e = 0; e < arc.events().size(); ++e) {
    const std::string& label = arc.event_label(e);
    if (!label.ends_with("->stick")) continue;
    ++stick_events;
    const int i = std::stoi(label.substr(1, label.find(':') - 1));
    CHECK(arc.state_after(e)[64 + i] == 0.0);
  }
  INFO(stuck_at_end << " contacts stuck at the end, " << stick_events << " stick events");
  CHECK(stuck_at_end + stick_events > 0);  // the checks above ran

  // The same run by Moreau: same event labels; times and final state close.
  const ChainRun mo = moreau_run(chain, 10.0, 1e-4);
  const auto got = events_of(arc);
  REQUIRE(got.size() == mo.events.size());
  double worst = 0.0;
  for (std::size_t e = 0; e < got.size(); ++e) {
    CHECK(got[e].label == mo.events[e].label);
    worst = std::max(worst, std::abs(got[e].t - mo.events[e].t));
  }
  INFO("largest event time difference " << worst);
  CHECK(worst <= 1e-3);
  CHECK((state.x - mo.x).cwiseAbs().maxCoeff() < 1e-2);
}

// Two masses, contact 0 between mass 0 and the ground, contact 1 between the masses (relative
// velocity, equal and opposite reactions): H G = [1 -1; -1 2] is not diagonal, so stuck sets are
// LU-factorized. Moreau must log the same phase changes.
TEST_CASE("Contacts with coupled multipliers (H G not diagonal) agree with Moreau", "[contacts][event_driven][coupled]") {
  Matrix A = Matrix::Zero(4, 4), B = Matrix::Zero(4, 1), H = Matrix::Zero(2, 4);
  A(0, 2) = A(1, 3) = 1.0;
  A(2, 0) = -2.0, A(2, 1) = 1.0, A(3, 0) = 1.0, A(3, 1) = -1.0;  // springs wall-0 and 0-1
  B(2, 0) = 1.0;
  H(0, 2) = 1.0;
  H(1, 2) = -1.0, H(1, 3) = 1.0;
  const LureInclusion inclusion{.system = {.A = A, .B = B, .C = Matrix::Zero(0, 4), .G = H.transpose(), .H = H},
                                .map = DiagonalMap::product(SignMap(-0.3, 0.3), SignMap(-0.15, 0.15))};
  const InputSignal input = [](double t, VectorRef u) { u[0] = 1.2 * std::sin(1.5 * t); };
  ContactEventDriven solver(inclusion, per_contact(tight(12.0)));
  ContactState state = solver.make_state(Vector::Zero(4), 0.0, input);
  HybridArc arc;
  REQUIRE(solver.run(state, arc).ok());
  CHECK(solver.stats().stuck_set_factorizations >= 2);
  const auto got = events_of(arc);
  INFO("event-driven: " << labels_text(got));
  REQUIRE(got.size() >= 6);
  for (double h : {1e-4, 2.5e-5}) {
    MoreauOptions o;
    o.h = h;
    o.t_end = 12.0;
    o.record_every = 0;
    MoreauState ms = make_moreau_state(inclusion, Vector::Zero(4), 0.0, input);
    HybridArc marc;
    REQUIRE(simulate_moreau(inclusion, ms, o, marc).ok());
    const auto want = events_of(marc);
    INFO("h = " << h << " Moreau: " << labels_text(want));
    REQUIRE(want.size() == got.size());
    for (std::size_t e = 0; e < got.size(); ++e) {
      CHECK(got[e].label == want[e].label);
      CHECK(std::abs(got[e].t - want[e].t) <= 20.0 * h);
    }
    CHECK((state.x - ms.x).cwiseAbs().maxCoeff() < 20.0 * h);
  }
}

TEST_CASE("ContactEventDriven refuses what it cannot simulate, with messages that say why", "[contacts][event_driven][errors]") {
  const models::InclusionModel chain = models::friction_chain_model({.N = 2});
  const EventDrivenOptions options = per_contact(tight(1.0));

  SECTION("an unbounded set value") {
    const DiagonalMap map = DiagonalMap::product(SignMap(-1, 1), IntervalNormalCone(0.0, std::numeric_limits<double>::infinity()));
    require_throws<ModelError>([&] { (void)ContactEventDriven(LureInclusion{chain.inclusion.system, map}, options); }, {"unbounded"});
  }
  SECTION("a map of the wrong dimension") {
    require_throws<ModelError>([&] { (void)ContactEventDriven(LureInclusion{chain.inclusion.system, DiagonalMap(SignMap(-1, 1))}, options); }, {"the map has 1 components but the system's G has 2 columns"});
  }
  SECTION("a multiplier that does not act against its velocity") {
    LureSystem reversed = chain.inclusion.system;
    reversed.G.col(1) *= -1.0;
    require_throws<ModelError>([&] { (void)ContactEventDriven(LureInclusion{reversed, chain.inclusion.map}, options); }, {"(H G)_11 = -1"});
  }
  SECTION("a feedthrough with a time-varying input") {
    LureSystem fed = chain.inclusion.system;
    fed.D = Matrix::Ones(2, 1);
    const ContactEventDriven solver(LureInclusion{fed, chain.inclusion.map}, options);
    const InputSignal sine = [](double t, VectorRef u) { u[0] = std::sin(t); };
    require_throws<ArgumentError>([&] { (void)solver.make_state(Vector::Zero(4), 0.0, sine); }, {"feedthrough"});
    CHECK_NOTHROW(solver.make_state(Vector::Zero(4), 0.0, constant_input(Vector::Ones(1))));
    ContactState state = solver.make_state(Vector::Zero(4), 0.0, constant_input(Vector::Ones(1)));
    state.input = sine;  // swapped after make_state: run() refuses it too
    HybridArc arc;
    ContactEventDriven runner(LureInclusion{fed, chain.inclusion.map}, options);
    require_throws<ArgumentError>([&] { (void)runner.run(state, arc); }, {"feedthrough"});
  }
  SECTION("stuck contacts whose multipliers are not determined (H_S G_S singular)") {
    Matrix A = -Matrix::Identity(2, 2), H = Matrix::Ones(2, 2);
    const LureSystem twin{.A = A, .B = Matrix::Zero(2, 0), .C = Matrix::Zero(0, 2), .G = Matrix::Identity(2, 2), .H = H};
    ContactEventDriven solver(LureInclusion{twin, DiagonalMap::product(SignMap(-1, 1), SignMap(-1, 1))}, per_contact(options));
    require_throws<ModelError>([&] { (void)solver.make_state(Vector::Zero(2)); }, {"singular", "{0, 1}"});
  }
  SECTION("a non-finite input, when it is met") {
    ContactEventDriven solver(chain.inclusion, per_contact(options));
    ContactState state = solver.make_state(chain.x0, 0.0, chain.input);
    state.input = [](double t, VectorRef u) { u[0] = t < 0.5 ? std::sin(t) : std::numeric_limits<double>::quiet_NaN(); };
    HybridArc arc;
    require_throws<ArgumentError>([&] { (void)solver.run(state, arc); }, {"not finite"});
  }
  SECTION("bad states and options") {
    ContactEventDriven solver(chain.inclusion, per_contact(options));
    REQUIRE_THROWS_AS(solver.make_state(Vector::Zero(3)), ArgumentError);
    REQUIRE_THROWS_AS(solver.make_state(Vector::Constant(4, std::nan(""))), ArgumentError);
    ContactState state = solver.make_state(chain.x0, 0.0, chain.input);
    HybridArc arc;
    state.regions = {1, 7};
    require_throws<ArgumentError>([&] { (void)solver.run(state, arc); }, {"out of range"});
    state.regions = {1, 1};
    state.x[3] = 0.5;  // contact 1 claimed stuck while v_1 = 0.5
    require_throws<ArgumentError>([&] { (void)solver.run(state, arc); }, {"contact 1 is in region stick"});
    EventDrivenOptions bad = options;
    bad.rtol = -1.0;
    REQUIRE_THROWS_AS(ContactEventDriven(chain.inclusion, bad), ArgumentError);
  }
}

TEST_CASE("Stribeck contacts: the continued branches and the stick multiplier stay consistent", "[contacts][event_driven][stribeck]") {
  // Not monotone, so no Moreau reference; checked against itself: every stuck stretch holds
  // v = 0 exactly, and every slip has the sign its label says. The static levels are high enough
  // for the forcing (F0 = 1.5) to let contacts stick; at 0.2 they only ever reverse, and the stick
  // checks had nothing to check.
  const models::InclusionModel chain = models::friction_chain_model({.N = 3});
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> parts;
  for (int i = 0; i < 3; ++i)
    parts.push_back(std::make_shared<const StribeckFriction>(
        StribeckParameters{.static_level = 0.6 + 0.1 * i, .T1 = 0.05, .T2 = -0.1, .w1 = 5.0, .w2 = 2.0, .viscous = 0.02}));
  ContactEventDriven solver(LureInclusion{chain.inclusion.system, DiagonalMap(parts)}, per_contact(tight(10.0)));
  ContactState state = solver.make_state(chain.x0, 0.0, chain.input);
  HybridArc arc;
  REQUIRE(solver.run(state, arc).ok());
  REQUIRE(arc.events().size() >= 4);
  int sticks = 0;
  for (std::size_t e = 0; e < arc.events().size(); ++e) {
    const std::string& label = arc.event_label(e);
    const int i = label[1] - '0';
    const double v_after = arc.state_after(e)[3 + i];
    INFO(label << " at t = " << arc.events()[e].time << ", v after = " << v_after);
    if (label.ends_with("->stick")) {
      ++sticks;
      CHECK(v_after == 0.0);
    }
  }
  INFO(sticks << " stick events");
  CHECK(sticks >= 1);
  // Between events every sample's velocities have the signs of its phase: 0 in stick, > 0 in
  // slip+, < 0 in slip- (up to the integration tolerance at the stretch's ends).
  long slipping_samples = 0;
  for (std::size_t k = 0; k < arc.size(); ++k) {
    const std::string& phase = arc.mode_names()[arc.mode(k)];
    std::size_t from = 0;
    for (int i = 0; i < 3; ++i) {
      const std::size_t to = phase.find(',', from);
      const std::string contact = phase.substr(from, to == std::string::npos ? std::string::npos : to - from);
      from = to + 1;
      const double v = arc.state(k)[3 + i];
      INFO("t = " << arc.time(k) << ", phase " << phase << ", v" << i << " = " << v);
      if (contact == "stick") CHECK(v == 0.0);
      if (contact == "slip+") CHECK(v >= -1e-9);
      if (contact == "slip-") CHECK(v <= 1e-9);
      if (contact != "stick") ++slipping_samples;
    }
  }
  CHECK(slipping_samples > 0);
}

TEST_CASE("Simultaneous events: twin contacts change at the same instant, one event each, in index order",
          "[contacts][event_driven][simultaneous]") {
  // Two identical, uncoupled masses under the same forcing: every root of contact 0 is a root of
  // contact 1 at the same t. Each gets its own event (j and j + 1) at that t.
  Matrix A = Matrix::Zero(4, 4), B = Matrix::Zero(4, 1), H = Matrix::Zero(2, 4);
  A(0, 2) = A(1, 3) = 1.0;
  A(2, 0) = A(3, 1) = -1.0;
  A(2, 2) = A(3, 3) = -0.05;
  B(2, 0) = B(3, 0) = 1.0;
  H(0, 2) = H(1, 3) = 1.0;
  const LureInclusion inclusion{.system = {.A = A, .B = B, .C = Matrix::Zero(0, 4), .G = H.transpose(), .H = H},
                                .map = DiagonalMap::product(SignMap(-0.4, 0.4), SignMap(-0.4, 0.4))};
  const InputSignal input = [](double t, VectorRef u) { u[0] = std::sin(2.0 * t); };
  ContactEventDriven solver(inclusion, per_contact(tight(10.0)));
  ContactState state = solver.make_state(Vector::Zero(4), 0.0, input);
  HybridArc arc;
  REQUIRE(solver.run(state, arc).ok());
  const auto got = events_of(arc);
  INFO(labels_text(got));
  REQUIRE(got.size() >= 6);
  REQUIRE(got.size() % 2 == 0);
  for (std::size_t e = 0; e < got.size(); e += 2) {
    CHECK(got[e].t == got[e + 1].t);
    CHECK(got[e].label.substr(0, 3) == "c0:");
    CHECK(got[e + 1].label == "c1:" + got[e].label.substr(3));
    CHECK(arc.events()[e + 1].jump_index == arc.events()[e].jump_index + 1);
  }
  CHECK(state.x[0] == state.x[1]);
  CHECK(state.x[2] == state.x[3]);
  // Moreau reports the same pairs, in the same order.
  MoreauOptions o;
  o.h = 1e-4;
  o.t_end = 10.0;
  o.record_every = 0;
  MoreauState ms = make_moreau_state(inclusion, Vector::Zero(4), 0.0, input);
  HybridArc marc;
  REQUIRE(simulate_moreau(inclusion, ms, o, marc).ok());
  const auto want = events_of(marc);
  REQUIRE(want.size() == got.size());
  for (std::size_t e = 0; e < got.size(); ++e) CHECK(got[e].label == want[e].label);
}

TEST_CASE("A declared input time scale bounds the step, as max_step does", "[contacts][event_driven][time_scale]") {
  const models::InclusionModel model = models::forced_friction_model({.Fc = 0.8});
  EventDrivenOptions free_options = tight(model.t_end);
  free_options.max_step = 0.0;
  ContactEventDriven solver(model.inclusion, per_contact(free_options));
  ContactState bounded = solver.make_state(model.x0, 0.0, model.input, /*input_time_scale=*/0.01);
  CHECK(bounded.input_time_scale == 0.01);
  HybridArc a1, a2;
  ContactState unbounded = bounded;
  unbounded.input_time_scale = 0.0;
  const EventDrivenSummary s1 = solver.run(bounded, a1);
  const EventDrivenSummary s2 = solver.run(unbounded, a2);
  REQUIRE(s1.ok());
  REQUIRE(s2.ok());
  CHECK(s1.steps >= static_cast<long>(model.t_end / 0.01));
  CHECK(s2.steps < s1.steps);
  ContactState bad = bounded;
  bad.input_time_scale = -1.0;
  HybridArc a3;
  require_throws<ArgumentError>([&] { (void)solver.run(bad, a3); }, {"input_time_scale"});
  require_throws<ArgumentError>([&] { (void)solver.make_state(model.x0, 0.0, model.input, -1.0); },
                                {"make_state: input_time_scale = -1"});
}

// The paper's rotor (Stribeck law (18): non-monotone branches with non-zero slopes, so the
// continued branches and the analytic Jacobian matter) and the belt (feedthrough D = -1 under a
// constant belt velocity): the same events as the l = 1 automaton.
TEST_CASE("l = 1 rotor and belt: the same events as the stick/slip automaton", "[contacts][event_driven][rotor]") {
  struct Case {
    const char* name;
    LureSystem system;
    DiagonalMap map;
    Vector x0;
    InputSignal input;
    double t_end;
  };
  const models::PaperRotor paper = models::paper_rotor();
  const models::InclusionModel belt = models::belt_friction_model();
  const double voltage = paper.input_voltage;
  std::vector<Case> cases;
  cases.push_back({"rotor", paper.system(), DiagonalMap(StribeckFriction(paper.friction())), paper.x0,
                   [voltage](double, VectorRef u) { u[0] = voltage; }, 20.0});
  cases.push_back({"belt", belt.inclusion.system, belt.inclusion.map, belt.x0, belt.input, 30.0});
  for (const Case& c : cases) {
    INFO(c.name);
    EventDrivenOptions options = tight(c.t_end);
    const HybridAutomaton automaton = make_stick_slip_automaton(LureInclusion{c.system, c.map.component_ptr(0)});
    Context ctx = automaton.make_context(c.x0, 0.0, c.input);
    const std::string initial_mode = automaton.mode(ctx.mode()).name;
    HybridArc reference;
    REQUIRE(simulate_event_driven(automaton, ctx, options, reference).ok());
    ContactEventDriven solver(LureInclusion{c.system, c.map}, per_contact(options));
    ContactState state = solver.make_state(c.x0, 0.0, c.input);
    CHECK(solver.inclusion().map.component(0).region_name(state.regions[0]) == initial_mode);
    HybridArc arc;
    REQUIRE(solver.run(state, arc).ok());
    const auto want = events_of(reference), got = events_of(arc);
    INFO("automaton: " << labels_text(want));
    INFO("contacts:  " << labels_text(got));
    REQUIRE(want.size() >= 1);
    REQUIRE(got.size() == want.size());
    for (std::size_t e = 0; e < want.size(); ++e) {
      CHECK(got[e].label == want[e].label);
      CHECK(got[e].t == Approx(want[e].t).margin(1e-7));
    }
    CHECK((state.x - ctx.state()).cwiseAbs().maxCoeff() < 1e-6 * (1.0 + ctx.state().cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("A release whose root is exactly zero at the start is caught at the first step end", "[contacts][event_driven][safety_net]") {
  // rho(0) = [-1, 0]: at rest at t = 0 the required multiplier is exactly hi = 0 and rising with
  // sin 2t, so the root lambda - hi is exactly 0 when CVODE starts, and CVODE takes its positive
  // value a moment later as the start value: no crossing. The step-end check releases it.
  const models::InclusionModel model = models::forced_friction_model({.Fc = 0.8});
  const DiagonalMap one_sided = SignMap(-1.0, 0.0);
  ContactEventDriven solver(LureInclusion{model.inclusion.system, one_sided}, per_contact(tight(2.0)));
  ContactState state = solver.make_state(model.x0, 0.0, model.input);
  REQUIRE(state.regions == std::vector<int>{1});  // lambda = hi exactly: still stuck
  HybridArc arc;
  const EventDrivenSummary summary = solver.run(state, arc);
  REQUIRE(summary.ok());
  REQUIRE(!arc.events().empty());
  CHECK(arc.event_label(0) == "stick->slip+");
  CHECK(arc.events()[0].time < 1e-3);
  CHECK(summary.interior_crossings == 1);
  // From then on it slips forward with friction 0 and cannot stick on its way back unless
  // the velocity returns to 0: every state after the release has v >= 0 while in slip+.
  long slip_samples = 0;
  for (std::size_t k = 0; k < arc.size(); ++k)
    if (arc.mode_names()[arc.mode(k)] == "slip+") {
      ++slip_samples;
      CHECK(arc.state(k)[1] >= -1e-9);
    }
  CHECK(slip_samples >= 2);  // the samples at the release and at the end at least
}

// An independent event-driven reference for l > 1: the feed-forward chain (mass i pulled towards
// mass i - 1 only), which couple() can build as the product of one stick/slip automaton per mass
// (3^N modes, enumerated). Both event-driven solutions must agree to the integration tolerance:
// the same events ("m<i>.<change>" there, "c<i>:<change>" here) at the same times.
TEST_CASE("Feed-forward chains: the same events as the couple()d product of stick/slip automata",
          "[contacts][event_driven][product]") {
  for (int N : {2, 4, 5}) {
    INFO("N = " << N);
    Matrix A = Matrix::Zero(2 * N, 2 * N), B = Matrix::Zero(2 * N, 1), G = Matrix::Zero(2 * N, N), H = Matrix::Zero(N, 2 * N);
    std::vector<std::shared_ptr<const ScalarSetValuedMap>> contacts;
    std::vector<Component> parts;
    for (int i = 0; i < N; ++i) {
      A(2 * i, 2 * i + 1) = 1.0;
      A(2 * i + 1, 2 * i) = -1.0;
      A(2 * i + 1, 2 * i + 1) = -0.05;
      if (i > 0) A(2 * i + 1, 2 * (i - 1)) = 1.0;
      G(2 * i + 1, i) = 1.0;
      H(i, 2 * i + 1) = 1.0;
      const auto contact = std::make_shared<const SignMap>(-models::friction_chain_bound(i), models::friction_chain_bound(i));
      contacts.push_back(contact);
      Matrix a(2, 2), b(2, 1), c(1, 2), g(2, 1), hh(1, 2);
      a << 0, 1, -1.0, -0.05;
      b << 0, 1.0;
      c << 1, 0;
      g << 0, 1;
      hh << 0, 1;
      std::string name = std::to_string(i);
      name.insert(name.begin(), 'm');
      Component part{.name = name,
                     .automaton = make_stick_slip_automaton(LureInclusion{LureSystem{.A = a, .B = b, .C = c, .G = g, .H = hh}, contact})};
      if (i > 0)
        part.input = [i](double, ConstVectorRef, const ComponentOutputs& y, VectorRef u) { u[0] = y[static_cast<std::size_t>(i - 1)][0]; };
      parts.push_back(std::move(part));
    }
    B(1, 0) = 1.0;
    const InputSignal forcing = [](double t, VectorRef u) { u[0] = 1.5 * std::sin(2.0 * t); };
    const HybridAutomaton product = couple(std::move(parts), 1).automaton;
    Context ctx = product.make_context(Vector::Zero(2 * N), 0.0, forcing);
    HybridArc reference;
    REQUIRE(simulate_event_driven(product, ctx, tight(10.0), reference).ok());

    const LureSystem system{.A = A, .B = B, .C = Matrix::Zero(0, 2 * N), .G = G, .H = H};
    ContactEventDriven solver(LureInclusion{system, DiagonalMap(contacts)}, per_contact(tight(10.0)));
    ContactState state = solver.make_state(Vector::Zero(2 * N), 0.0, forcing);
    HybridArc arc;
    REQUIRE(solver.run(state, arc).ok());
    const auto want = events_of(reference), got = events_of(arc);
    INFO("product:     " << labels_text(want));
    INFO("per contact: " << labels_text(got));
    REQUIRE(want.size() >= static_cast<std::size_t>(2 * N));
    REQUIRE(got.size() == want.size());
    for (std::size_t e = 0; e < want.size(); ++e) {
      const std::string& w = want[e].label;  // "m3.slip+->stick"
      const auto dot = w.find('.');
      std::string expected = "c";
      expected.append(w, 1, dot - 1).append(":").append(w, dot + 1);
      CHECK(got[e].label == expected);
      CHECK(got[e].t == Approx(want[e].t).margin(1e-7));
    }
    CHECK((state.x - ctx.state()).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(solver.stats().region_vectors_visited <= static_cast<long>(got.size()) + 1);
  }
}

TEST_CASE("Output grid and per-step samples come from the dense output, between the events", "[contacts][event_driven][output]") {
  const models::InclusionModel model = models::forced_friction_model({.Fc = 0.8});
  EventDrivenOptions options = tight(5.0);
  options.output_interval = 0.25;
  ContactEventDriven solver(model.inclusion, per_contact(options));
  ContactState state = solver.make_state(model.x0, 0.0, model.input);
  HybridArc arc;
  REQUIRE(solver.run(state, arc).ok());
  // The grid times 0.25 k (0 < k < 20) are all there, with the state of the reference run.
  const HybridAutomaton automaton = models::stick_slip_automaton(model);
  Context ctx = automaton.make_context(model.x0, 0.0, model.input);
  HybridArc reference;
  REQUIRE(simulate_event_driven(automaton, ctx, options, reference).ok());
  int found = 0, compared = 0;
  for (std::size_t k = 0; k < arc.size(); ++k) {
    const double t = arc.time(k), grid = std::round(t / 0.25) * 0.25;
    if (std::abs(t - grid) > 1e-12 || t <= 0.0 || t >= 5.0) continue;
    ++found;
    for (std::size_t r = 0; r < reference.size(); ++r)
      if (std::abs(reference.time(r) - t) <= 1e-12) {
        ++compared;
        CHECK((arc.state(k) - reference.state(r)).cwiseAbs().maxCoeff() < 1e-6);
        break;
      }
  }
  CHECK(found >= 19);
  CHECK(compared == found);  // the reference run has every grid time too
  for (std::size_t k = 1; k < arc.size(); ++k) CHECK(arc.time(k) >= arc.time(k - 1));

  EventDrivenOptions every = tight(5.0);
  every.record_every_step = true;
  ContactEventDriven stepwise(model.inclusion, per_contact(every));
  ContactState s2 = stepwise.make_state(model.x0, 0.0, model.input);
  HybridArc arc2;
  const EventDrivenSummary summary = stepwise.run(s2, arc2);
  REQUIRE(summary.ok());
  CHECK(static_cast<long>(arc2.size()) >= summary.steps);
}

TEST_CASE("Options the per-contact solver cannot carry out are refused when it is made, by name",
          "[contacts][event_driven][options]") {
  const models::InclusionModel chain = models::friction_chain_model({.N = 3});
  const EventDrivenOptions good = per_contact(tight(1.0));
  CHECK_NOTHROW(ContactEventDriven(chain.inclusion, good));
  auto refused = [&](EventDrivenOptions o, std::initializer_list<const char*> parts) {
    require_throws<ArgumentError>([&] { (void)ContactEventDriven(chain.inclusion, o); }, parts);
  };
  SECTION("in-step guard checks") {
    EventDrivenOptions o = good;
    o.interior_guard_checks = 4;
    refused(o, {"ContactEventDriven does not carry out", "interior_guard_checks = 4", "leave interior_guard_checks unset"});
    // Unset (the default) asks for none: the options of a simulate_event_driven run serve as they are.
    CHECK_NOTHROW(ContactEventDriven(chain.inclusion, tight(1.0)));
  }
  SECTION("an event time tolerance") {
    EventDrivenOptions o = good;
    o.event_time_tolerance = 1e-9;
    refused(o, {"event_time_tolerance = 1e-09", "leave event_time_tolerance at 0"});
  }
  SECTION("a guard zero band") {
    EventDrivenOptions o = good;
    o.guard_zero_band = 1e-8;
    refused(o, {"guard_zero_band = 1e-08", "leave guard_zero_band at its default"});
  }
  SECTION("an invariant tolerance") {
    EventDrivenOptions o = good;
    o.invariant_tolerance = 1e-6;
    refused(o, {"invariant_tolerance = 1e-06", "leave invariant_tolerance at its default"});
  }
  SECTION("all of them at once, one line each") {
    EventDrivenOptions o = tight(1.0);
    o.interior_guard_checks = 2;
    o.event_time_tolerance = 1e-9;
    o.guard_zero_band = 1e-8;
    o.invariant_tolerance = 1e-6;
    refused(o, {"interior_guard_checks", "\nevent_time_tolerance", "\nguard_zero_band", "\ninvariant_tolerance"});
  }
}

TEST_CASE("output_times and the progress callback are carried out by the per-contact solver",
          "[contacts][event_driven][options]") {
  const models::InclusionModel model = models::forced_friction_model({.Fc = 0.8});
  EventDrivenOptions options = tight(5.0);
  options.output_times = {0.3, 1.7, 2.2, 4.05};
  const HybridAutomaton automaton = models::stick_slip_automaton(model);
  Context ctx = automaton.make_context(model.x0, 0.0, model.input);
  HybridArc reference;
  REQUIRE(simulate_event_driven(automaton, ctx, options, reference).ok());

  long progress_calls = 0;
  double last_progress_t = -1.0;
  bool progress_in_order = true;
  EventDrivenOptions contact_options = per_contact(options);
  contact_options.progress = [&](double t, long, long) {
    ++progress_calls;
    progress_in_order = progress_in_order && t > last_progress_t;
    last_progress_t = t;
  };
  contact_options.progress_interval_s = 1e-9;  // every 256th step
  ContactEventDriven solver(model.inclusion, contact_options);
  ContactState state = solver.make_state(model.x0, 0.0, model.input);
  HybridArc arc;
  const EventDrivenSummary summary = solver.run(state, arc);
  REQUIRE(summary.ok());
  CHECK(summary.warnings.empty());
  for (double t : options.output_times) {
    INFO("t = " << t);
    auto sample_at = [t](const HybridArc& a) {
      for (std::size_t k = 0; k < a.size(); ++k)
        if (a.time(k) == t) return static_cast<long>(k);
      return -1L;
    };
    const long k = sample_at(arc), r = sample_at(reference);
    REQUIRE(k >= 0);
    REQUIRE(r >= 0);
    CHECK((arc.state(static_cast<std::size_t>(k)) - reference.state(static_cast<std::size_t>(r))).cwiseAbs().maxCoeff() < 1e-6);
  }
  REQUIRE(summary.steps >= 256);
  CHECK(progress_calls >= 1);
  CHECK(progress_calls <= summary.steps / 256 + 1);
  CHECK(progress_in_order);
}

TEST_CASE("The per-contact solver stops on the shared Zeno ring, counted and named as simulate_event_driven does",
          "[contacts][event_driven][zeno]") {
  const models::InclusionModel model = models::forced_friction_model({.Fc = 0.8});
  EventDrivenOptions options = per_contact(tight(model.t_end));
  options.zeno_events = 3;
  options.zeno_window = 2.0 * model.t_end;  // any three event instants of the run are "too close"
  ContactEventDriven solver(model.inclusion, options);
  ContactState state = solver.make_state(model.x0, 0.0, model.input);
  HybridArc arc;
  const EventDrivenSummary summary = solver.run(state, arc);
  REQUIRE(summary.termination == Termination::zeno);
  CHECK(summary.zeno_stops == 1);
  CHECK(summary.jumps >= 3);
  CHECK_THAT(summary.message, Catch::Contains("Zeno behaviour: 3 event instants") && Catch::Contains("cycle"));
  CHECK(state.t == summary.t_final);
  CHECK(arc.time(arc.size() - 1) == summary.t_final);
}
