// Builds against an installed hysim and touches every library: a user's own automaton simulated
// event-driven, a relay inclusion by Moreau time-stepping, an observer designed through CSDP, a
// user's own time-dependent gate run in pieces with a sampler, the online PWL observer, the exact
// PWL paradigm, an experiment log written and read back, the model catalogue with a model of
// the user's own joining it, and a mechanical system of the user's own with impacts (a mass
// bouncing between two stops) in both paradigms and the hybrid strategy, and a circuit of the
// user's own (a capacitor charged through a diode) as a linear complementarity system, and a
// nonlinear Lagrangian system of the user's own (a rod striking a floor).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/catalogue.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/models/relay.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "hysim/solvers/moreau.hpp"
#include "hysim/experiments/experiment_log.hpp"
#include "hysim/observers/sampled_pwl_observer.hpp"
#include "hysim/solvers/pwl_exact.hpp"
#include "hysim/solvers/impact_hybrid.hpp"
#include "hysim/solvers/complementarity_stepping.hpp"

int main() {
  using namespace hysim;
  HybridAutomaton::Builder b(1);
  b.add_mode({.name = "ramp", .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx[0] = 1.0; }});
  b.add_transition({.name = "wrap", .from = "ramp", .to = "ramp",
                    .guard = [](double, ConstVectorRef x, ConstVectorRef, VectorRef g) { g[0] = x[0] - 1.0; },
                    .direction = CrossingDirection::rising,
                    .reset = [](double, ConstVectorRef, ConstVectorRef, VectorRef xp) { xp[0] = 0.0; }});
  const HybridAutomaton sawtooth = b.build();
  Context ctx = sawtooth.make_context("ramp", Vector::Zero(1));
  EventDrivenOptions opt;
  opt.t_end = 3.5;
  HybridArc arc;
  const auto summary = simulate_event_driven(sawtooth, ctx, opt, arc);
  std::printf("event-driven: %s\n", summary.brief_report().c_str());

  const models::InclusionModel relay = models::relay_model({.a = 2.0, .b = 0.5, .x0 = 1.0});
  MoreauState state = make_moreau_state(relay.inclusion, relay.x0, 0.0, relay.input);
  MoreauOptions moreau;
  moreau.h = 1e-3;
  moreau.t_end = 2.0;
  HybridArc relay_arc;
  const auto stepped = simulate_moreau(relay.inclusion, state, moreau, relay_arc);
  std::printf("moreau: %s\n", stepped.brief_report().c_str());

  const models::PaperRotor rotor = models::paper_rotor();
  // The loop transformation with the friction law's own steepest slope (the paper's -0.02 is not enough).
  const LoopTransformation loop = loop_transform(rotor.inclusion());
  const auto design = design_lure_observer(loop.inclusion.system);
  std::printf("design: %s\n", design.brief_report().c_str());

  // A gate of the user's own, open while sin(3 t) > 0.95 (windows 0.07 s wide): a state that never
  // moves, so only the declared time scale keeps CVODE from stepping over the windows; and a
  // sampler that counts, time-triggered every 0.25 s. Run in 100 pieces.
  HybridAutomaton::Builder g(2);
  for (const char* name : {"closed", "open"})
    g.add_mode({.name = name, .flow = [](double, ConstVectorRef, ConstVectorRef, VectorRef dx) { dx.setZero(); }});
  auto window = [](double t, ConstVectorRef, ConstVectorRef, VectorRef v) { v[0] = std::sin(3.0 * t) - 0.95; };
  g.add_transition({.name = "opens", .from = "closed", .to = "open", .guard = window,
                    .direction = CrossingDirection::rising, .time_scale = 0.01});
  g.add_transition({.name = "closes", .from = "open", .to = "closed", .guard = window,
                    .direction = CrossingDirection::falling, .time_scale = 0.01});
  for (const char* from : {"closed", "open"})
    g.add_transition({.name = "sample", .from = from, .to = from,
                      .reset = [](double, ConstVectorRef x, ConstVectorRef, VectorRef xp) { xp = x; xp[1] += 1.0; },
                      .period = 0.25});
  EventDrivenOptions gate_options;
  gate_options.t_end = 10.0;
  const HybridAutomaton gate_model = g.build();
  EventDrivenSimulator gate(gate_model, gate_model.make_context("closed", Vector::Zero(2)), gate_options);
  for (int k = 1; k <= 100; ++k) gate.advance_to(0.1 * k);
  long openings = 0;
  for (std::size_t k = 0; k < gate.arc().events().size(); ++k) openings += gate.arc().event_label(k) == "opens";
  const bool gate_ok = gate.summary().ok() && openings == 5 && gate.context().state()[1] == 41.0;
  std::printf("gate: %ld openings (5 expected), %g samples (41 expected: t = 0, 0.25, ..., 10)\n", openings, gate.context().state()[1]);

  // The online switched observer of a one-sided oscillator, against the exact plant.
  BimodalPwlSystem oscillator;
  oscillator.A1 = (Matrix(2, 2) << 0.0, 1.0, -4.0, -0.4).finished();
  oscillator.A2 = (Matrix(2, 2) << 0.0, 1.0, -1.0, -0.4).finished();
  oscillator.B = (Matrix(2, 1) << 0.0, 1.0).finished();
  oscillator.C = (Matrix(1, 2) << 1.0, 0.0).finished();
  oscillator.H = (Vector(2) << 1.0, 0.0).finished();
  const Matrix gain = (Matrix(2, 1) << 3.0, 2.0).finished();
  HybridArc exact_arc;
  const auto exact = simulate_pwl_exact(PwlSystem::from(oscillator), SinusoidalInput{1.0, 1.5}, 0.0, (Vector(2) << 0.5, 0.0).finished(),
                                        ExactPwlOptions{.t_end = 20.0, .output_interval = 0.01}, exact_arc);
  SampledPwlObserver observer(PwlSystem::from(oscillator), {gain, gain}, 0.01);
  SampledObserverState estimate = observer.make_state(Vector::Zero(2));
  double last_error = 0.0;
  for (std::size_t i = 0; i + 1 < exact_arc.size(); ++i) {
    if (exact_arc.time(i + 1) == exact_arc.time(i)) continue;  // the two samples of a switch
    const Vector y = oscillator.C * exact_arc.state(i);
    const Vector u = Vector::Constant(1, std::sin(1.5 * exact_arc.time(i)));
    observer.step(estimate, y, u);
    last_error = (estimate.xhat - exact_arc.state(i + 1)).norm();
  }
  std::printf("online observer: |e(20)| = %.3g\n", last_error);

  // An experiment log written and read back.
  namespace ex = hysim::experiments;
  const std::filesystem::path log_path = std::filesystem::temp_directory_path() / "hysim_consumer_log.csv";
  ex::ExperimentLog log;
  ex::LogSpec spec = ex::LogSpec::from_json(R"({"time": "t", "inputs": ["u"], "outputs": ["y"]})");
  log = ex::parse_experiment_log("t,u,y\n0,0,1\n0.01,0.5,2\n0.02,1,3\n", spec);
  ex::write_experiment_log(log_path, log);
  const ex::ExperimentLog back = ex::read_experiment_log(log_path, spec);
  std::filesystem::remove(log_path);
  const bool log_ok = back.time.size() == 3 && back.outputs(0, 2) == 3.0;

  // The catalogue: the sawtooth above joins it by name, next to the built-in models.
  models::register_hybrid_model({.name = "sawtooth",
                                 .description = "x rises at 1/s and wraps from 1 to 0",
                                 .states = {{"x", ""}},
                                 .build = [&](const models::ParameterValues&) { return sawtooth; },
                                 .initial_state = Vector::Zero(1),
                                 .default_t_end = 3.5});
  const models::HybridModelEntry* entry = models::find_hybrid_model("sawtooth");
  const models::MechanicalModelEntry* ball = models::find_mechanical_model("bouncing-ball");
  bool catalogue_ok = entry && ball;
  if (catalogue_ok) {
    const HybridAutomaton from_catalogue = entry->automaton(entry->defaults());
    Context start = entry->make_context(from_catalogue, entry->defaults(), entry->initial_state);
    HybridArc catalogue_arc;
    catalogue_ok = simulate_event_driven(from_catalogue, start, opt, catalogue_arc).ok() && catalogue_arc.events().size() == 3;
  }
  std::printf("catalogue: %s\n", models::model_names().c_str());

  // A unit mass between stops at x = -1 and x = 1, launched at 2 m/s without forces, e = 1:
  // it crosses the 2 m between the stops in 1 s, so impacts at t = 0.5, 1.5, 2.5 (x = 1, -1, 1).
  LinearMechanicalSystem shuttle{.M = Matrix::Identity(1, 1),
                                 .W = (Matrix(1, 2) << -1.0, 1.0).finished(),
                                 .g0 = Vector::Constant(2, 1.0),
                                 .restitution = Vector::Constant(2, 1.0),
                                 .contact_names = {"right", "left"}};
  EventDrivenOptions impact_options;
  impact_options.t_end = 3.0;
  ImpactEventDriven shuttle_solver(shuttle, impact_options);
  ImpactState shuttle_state = shuttle_solver.make_state(Vector::Zero(1), Vector::Constant(1, 2.0));
  HybridArc shuttle_arc;
  const bool shuttle_event = shuttle_solver.run(shuttle_state, shuttle_arc).ok() && shuttle_arc.events().size() == 3 &&
                             std::abs(shuttle_arc.event_time(1) - 1.5) < 1e-8 && shuttle_arc.event_label(1) == "left:impact";
  MoreauJeanOptions mj;
  mj.h = 1e-4;
  mj.t_end = 3.0;
  MoreauJeanState mj_state = make_moreau_jean_state(shuttle, Vector::Zero(1), Vector::Constant(1, 2.0));
  HybridArc mj_arc;
  const bool shuttle_mj = simulate_moreau_jean(shuttle, mj_state, mj, mj_arc).ok() && std::abs(mj_state.v[0] - shuttle_state.v[0]) < 1e-9 &&
                          std::abs(mj_state.q[0] - shuttle_state.q[0]) < 1e-3;
  HybridImpactOptions hybrid_options;
  hybrid_options.event = impact_options;
  HybridArc hybrid_arc;
  const bool shuttle_hybrid = simulate_impacts_hybrid(shuttle, Vector::Zero(1), Vector::Constant(1, 2.0), hybrid_options, hybrid_arc).ok();
  std::printf("shuttle: event %d, moreau-jean %d, hybrid %d\n", shuttle_event, shuttle_mj, shuttle_hybrid);

  // docs/complementarity.md's charger: C v' = i - v / R, 0 <= v - V + Rs i ⊥ i >= 0. From v = 0 the
  // diode conducts for ever: v = V R / (R + Rs) (1 - exp(-t / tau)), tau = C Rs R / (R + Rs).
  const double V = 5.0, Rs = 100.0, R = 900.0, Cap = 1e-5;
  LinearComplementaritySystem charger;
  charger.A = Matrix::Constant(1, 1, -1.0 / (R * Cap));
  charger.B = Matrix::Constant(1, 1, 1.0 / Cap);
  charger.C = Matrix::Constant(1, 1, 1.0);
  charger.D = Matrix::Constant(1, 1, Rs);
  charger.f0 = Vector::Constant(1, -V);
  charger.pairs = {{"D", true}};
  ComplementarityStepOptions lcs_options;
  lcs_options.h = 1e-7;  // the multiplier is implicit at the step end: first order, error about h / tau
  lcs_options.t_end = 2e-3;
  ComplementarityState lcs_state = make_complementarity_state(charger, Vector::Zero(1));
  HybridArc lcs_arc;
  const double tau = Cap * Rs * R / (R + Rs), v_end = V * R / (R + Rs) * (1.0 - std::exp(-2e-3 / tau));
  // The diode conducts from the start (the relation at v = 0 gives i = V / Rs): no switch.
  const bool charger_ok = simulate_complementarity(charger, lcs_state, lcs_options, lcs_arc).ok() && lcs_arc.events().empty() &&
                          lcs_arc.mode_name(0) == "D" && std::abs(lcs_state.x[0] - v_end) < 1e-4;
  std::printf("charger: v(2 ms) = %.9f V against %.9f V: %d\n", lcs_state.x[0], v_end, charger_ok);

  // A nonlinear Lagrangian system of the user's own: a bob on a 0.5 m rod, released horizontal,
  // strikes a floor 0.4 m below the pivot (gap 0.4 - 0.5 cos(q): a nonlinear gap) at the speed
  // energy gives, L q' = sqrt(2 g 0.4).
  LagrangianSystem rod;
  rod.dofs = 1;
  rod.contacts = 1;
  rod.mass = [](ConstVectorRef, MatrixRef M) { M(0, 0) = 0.25; };
  rod.force = [](double, ConstVectorRef q, ConstVectorRef, VectorRef f) { f[0] = -9.81 * 0.5 * std::sin(q[0]); };
  rod.gaps = [](ConstVectorRef q, VectorRef g) { g[0] = 0.4 - 0.5 * std::cos(q[0]); };
  rod.gradients = [](ConstVectorRef q, MatrixRef W) { W(0, 0) = 0.5 * std::sin(q[0]); };
  rod.restitution = Vector::Constant(1, 1.0);
  MoreauJeanOptions rod_options;
  rod_options.h = 1e-4;
  rod_options.t_end = 1.0;
  MoreauJeanState rod_state = make_moreau_jean_state(rod, Vector::Constant(1, -M_PI / 2.0), Vector::Zero(1));
  HybridArc rod_arc;
  const bool rod_run = simulate_moreau_jean(rod, rod_state, rod_options, rod_arc).ok() && !rod_arc.events().empty();
  const double bob_speed = rod_run ? 0.5 * std::abs(rod_arc.state_before(0)[1]) : 0.0;
  const bool rod_ok = rod_run && rod_arc.event_label(0) == "impact" && std::abs(bob_speed - std::sqrt(2.0 * 9.81 * 0.4)) < 1e-2;
  std::printf("rod: bob speed at the floor %.6f m/s against %.6f m/s: %d\n", bob_speed, std::sqrt(2.0 * 9.81 * 0.4), rod_ok);

  const bool ok = summary.ok() && arc.events().size() == 3 && stepped.ok() && state.x[0] == 0.0 && design.ok() &&
                  gate_ok && exact.ok() && last_error < 0.05 && log_ok && catalogue_ok && shuttle_event && shuttle_mj && shuttle_hybrid &&
                  charger_ok && rod_ok;  // |e(0)| = 0.5; the hold of y leaves O(h)
  return ok ? 0 : 1;
}
