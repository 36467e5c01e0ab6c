#include "hysim/runs/mechanical_runs.hpp"

#include <fmt/format.h>

#include <climits>
#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/solvers/impact_event_driven.hpp"
#include "hysim/solvers/impact_hybrid.hpp"
#include "hysim/solvers/moreau_jean.hpp"
#include "hysim/runs/inclusion_runs.hpp"

namespace hysim::runs {
namespace {

// The start state, with the run's own words for a state the model refuses.
void require_allowed(const models::MechanicalModelEntry& entry, const std::function<void()>& make) {
  try {
    make();
  } catch (const ArgumentError& e) {
    throw ArgumentError(fmt::format("{}: the initial state is not one the model allows{}: {}", entry.name,
                                    entry.allowed_states.empty() ? "" : " (" + entry.allowed_states + ")", e.what()));
  }
}

RunReport run_event(const models::MechanicalModel& model, const models::MechanicalModelEntry& entry, const SimulateRequest& request) {
  const EventDrivenOptions options = event_driven_options(request, model.t_end);
  ImpactOptions impact;
  impact.max_held_contacts = request.max_held_contacts.value_or(0);
  ImpactEventDriven solver(model.system, options, impact);
  ImpactState state;
  require_allowed(entry, [&] { state = solver.make_state(model.q0, model.v0, 0.0, model.input, model.input_time_scale); });
  RunReport run;
  const EventDrivenSummary summary = solver.run(state, run.arc);
  run.solver = "event";
  run.solver_text = fmt::format("event-driven impacts (CVODE {}, rtol = {}, atol = {})", to_string(summary.method_used), request.rtol,
                                request.atol);
  run.status = std::string(to_string(summary.termination));
  run.message = summary.message;
  run.usable = summary.termination == Termination::reached_end_time || summary.termination == Termination::zeno ||
               summary.termination == Termination::jump_limit || summary.termination == Termination::contact_limit;
  run.t_final = summary.t_final;
  run.final_mode = contact_phase_name(model.system, state.phases);
  run.final_state = state.x();
  run.jumps = summary.jumps;
  run.steps = summary.steps;
  run.wall_time_s = summary.wall_time_s;
  run.solver_figures = {{"impacts", std::to_string(solver.impacts())}};
  nlohmann::json accumulations = nlohmann::json::array();
  for (const ZenoAccumulation& z : solver.accumulations()) {
    run.solver_figures.emplace_back("accumulation", fmt::format("{}: t_inf = {:.12g} after {} impacts (ratio {:.9g}; skipped bounces "
                                                                "below {:.3g}; predictions agree to {:.3g})",
                                                                model.system.contact_name(z.contact), z.t_inf, z.impacts, z.ratio,
                                                                z.skipped_height, z.spread));
    accumulations.push_back({{"contact", model.system.contact_name(z.contact)},
                             {"t_inf", z.t_inf},
                             {"t_last_impact", z.t_last_impact},
                             {"impacts", z.impacts},
                             {"ratio", z.ratio},
                             {"spread", z.spread},
                             {"skipped_height", z.skipped_height}});
  }
  run.extra = {{"rtol", request.rtol}, {"atol", request.atol}, {"method", std::string(to_string(summary.method_used))},
               {"impacts", solver.impacts()}, {"accumulations", accumulations}};
  return run;
}

RunReport run_moreau_jean(const models::MechanicalModel& model, const models::MechanicalModelEntry& entry, const SimulateRequest& request) {
  MoreauJeanOptions options;
  options.t_end = request.t_end.value_or(model.t_end);
  options.h = request.h.value_or(1e-3);
  options.theta = request.theta.value_or(0.5);
  options.gamma = request.gamma;
  options.record_every = stepped_recording(request, options.t_end, options.h, options.max_steps, "Moreau-Jean").record_every;
  options.progress = progress_of(request, options.t_end, "events");
  options.progress_interval_s = request.progress_interval_s;
  MoreauJeanState state;
  require_allowed(entry, [&] {
    state = model.lagrangian ? make_moreau_jean_state(*model.lagrangian, model.q0, model.v0)
                             : make_moreau_jean_state(model.system, model.q0, model.v0, 0.0, model.input, model.input_time_scale);
  });
  RunReport run;
  MoreauJeanStepper stepper = model.lagrangian ? MoreauJeanStepper(*model.lagrangian, options) : MoreauJeanStepper(model.system, options);
  const MoreauJeanSummary summary = stepper.advance_to(options.t_end, state, run.arc);
  run.solver = "moreau-jean";
  run.solver_text = fmt::format("Moreau-Jean time-stepping (h = {}, theta = {}, gamma = {})", summary.h_used, summary.theta_used,
                                summary.gamma_used);
  run.status = std::string(to_string(summary.termination));
  run.message = summary.message;
  run.usable = summary.ok();
  run.t_final = summary.t_final;
  run.final_mode = contact_phase_name(stepper.system(), state.phases);
  run.final_state = state.x();
  run.jumps = summary.impacts + summary.phase_changes;
  run.steps = summary.steps;
  run.wall_time_s = summary.wall_time_s;
  run.solver_figures = {{"impacts", std::to_string(summary.impacts)},
                        {"contact steps", std::to_string(summary.contact_steps)},
                        {"min gap", fmt::format("{:.3g} (negative: the deepest penetration)", summary.min_gap)},
                        {"residual", fmt::format("{:.3g} (largest contact-problem residual)", summary.max_lcp_residual)}};
  run.extra = {{"h", summary.h_used},
               {"theta", summary.theta_used},
               {"gamma", summary.gamma_used},
               {"impacts", summary.impacts},
               {"contact_steps", summary.contact_steps},
               {"min_gap", summary.min_gap},
               {"max_lcp_residual", summary.max_lcp_residual}};
  return run;
}

RunReport run_hybrid(const models::MechanicalModel& model, const models::MechanicalModelEntry& entry, const SimulateRequest& request) {
  HybridImpactOptions options;
  options.event = event_driven_options(request, model.t_end);
  options.impact.max_held_contacts = request.max_held_contacts.value_or(0);
  options.moreau_jean.h = request.h.value_or(1e-3);
  options.moreau_jean.theta = request.theta.value_or(0.5);
  options.moreau_jean.gamma = request.gamma;
  options.moreau_jean.progress = progress_of(request, options.event.t_end, "events");
  options.moreau_jean.progress_interval_s = request.progress_interval_s;
  // Moreau–Jean may take any part of the run: its step count and recording are checked for all of it.
  options.moreau_jean.record_every =
      stepped_recording(request, options.event.t_end, options.moreau_jean.h, options.moreau_jean.max_steps, "Moreau-Jean").record_every;
  require_allowed(entry,
                  [&] { (void)ImpactEventDriven(model.system, options.event, options.impact).make_state(model.q0, model.v0, 0.0, model.input); });
  RunReport run;
  const HybridImpactSummary summary =
      simulate_impacts_hybrid(model.system, model.q0, model.v0, options, run.arc, model.input, model.input_time_scale);
  run.solver = "hybrid";
  run.solver_text = fmt::format("hybrid: event-driven impacts (CVODE {}, rtol = {}, atol = {}) and Moreau-Jean (h = {}, theta = {}, gamma = {})",
                                to_string(options.event.method), request.rtol, request.atol, options.moreau_jean.h, options.moreau_jean.theta,
                                options.moreau_jean.gamma);
  run.status = std::string(to_string(summary.termination));
  run.message = summary.message;
  run.usable = summary.ok() || summary.termination == Termination::jump_limit;
  run.t_final = summary.t_final;
  run.final_mode = contact_phase_name(model.system, summary.phases);
  run.final_state.resize(2 * model.system.dofs());
  run.final_state << summary.q, summary.v;
  run.jumps = static_cast<long>(run.arc.events().size());
  run.steps = summary.event_steps + summary.moreau_jean_steps;
  run.wall_time_s = summary.wall_time_s;
  run.solver_figures = {{"impacts", std::to_string(summary.impacts)},
                        {"steps", fmt::format("{} CVODE, {} Moreau-Jean", summary.event_steps, summary.moreau_jean_steps)}};
  nlohmann::json switches = nlohmann::json::array();
  for (const ParadigmSwitch& w : summary.switches) {
    run.solver_figures.emplace_back("switch", fmt::format("t = {:.12g}: {} -> {} ({})", w.t, w.from, w.to, w.reason));
    switches.push_back({{"t", w.t}, {"from", w.from}, {"to", w.to}, {"reason", w.reason}});
  }
  nlohmann::json accumulations = nlohmann::json::array();
  for (const ZenoAccumulation& z : summary.accumulations)
    accumulations.push_back({{"contact", model.system.contact_name(z.contact)}, {"t_inf", z.t_inf}, {"t_last_impact", z.t_last_impact},
                             {"impacts", z.impacts}, {"ratio", z.ratio}, {"spread", z.spread}, {"skipped_height", z.skipped_height}});
  run.extra = {{"rtol", request.rtol}, {"atol", request.atol}, {"h", options.moreau_jean.h}, {"theta", options.moreau_jean.theta},
               {"gamma", options.moreau_jean.gamma}, {"impacts", summary.impacts}, {"switches", switches},
               {"accumulations", accumulations}, {"event_steps", summary.event_steps}, {"moreau_jean_steps", summary.moreau_jean_steps}};
  return run;
}

}  // namespace

RunReport run_mechanical_model(const models::MechanicalModelEntry& entry, const ParameterValues& parameters, const SimulateRequest& request) {
  models::MechanicalModel model = entry.model(parameters);
  if (request.x0) {
    const Eigen::Index n = model.dofs();
    model.q0 = request.x0->head(n);
    model.v0 = request.x0->tail(n);
  }
  RunReport run = request.solver == "moreau-jean" ? run_moreau_jean(model, entry, request)
                  : request.solver == "hybrid"    ? run_hybrid(model, entry, request)
                                                  : run_event(model, entry, request);
  run.model = entry.name;
  run.states = model.states;
  run.parameter_table = entry.parameters;
  run.parameters = parameters.values();
  run.initial_state = model.x0();
  return run;
}

}  // namespace hysim::runs
