#include "hysim/runs/complementarity_runs.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"
#include "hysim/solvers/complementarity_stepping.hpp"
#include "hysim/runs/inclusion_runs.hpp"

namespace hysim::runs {

RunReport run_complementarity_model(const models::ComplementarityModelEntry& entry, const ParameterValues& parameters,
                                    const SimulateRequest& request) {
  models::ComplementarityModel model = entry.model(parameters);
  if (request.x0) model.x0 = *request.x0;
  ComplementarityStepOptions options;
  options.t_end = request.t_end.value_or(model.t_end);
  options.h = request.h.value_or(model.h);
  options.theta = request.theta.value_or(0.5);
  options.record_every = stepped_recording(request, options.t_end, options.h, options.max_steps, "complementarity").record_every;
  options.progress = progress_of(request, options.t_end, "switches");
  options.progress_interval_s = request.progress_interval_s;
  ComplementarityState state;
  try {
    state = make_complementarity_state(model.system, model.x0, 0.0, model.input, model.input_time_scale);
  } catch (const ArgumentError& e) {
    throw ArgumentError(fmt::format("{}: {}", entry.name, e.what()));
  }
  RunReport run;
  ComplementarityStepper stepper(model.system, options);
  const ComplementaritySummary summary = stepper.advance_to(options.t_end, state, run.arc);
  run.model = entry.name;
  run.solver = "moreau";
  run.solver_text = fmt::format("complementarity time-stepping (h = {}, theta = {}; Lemke's method per step)", summary.h_used,
                                summary.theta_used);
  run.status = std::string(to_string(summary.termination));
  run.message = summary.message;
  run.usable = summary.ok();
  run.t_final = summary.t_final;
  model.system.append_mode_name(state.on, run.final_mode);
  run.final_state = state.x;
  run.jumps = summary.switches;
  run.steps = summary.steps;
  run.wall_time_s = summary.wall_time_s;
  run.solver_figures = {{"switches", std::to_string(summary.switches)},
                        {"warm starts", fmt::format("{} of {} steps solved by the previous step's pairs", summary.warm_starts, summary.steps)},
                        {"residual", fmt::format("{:.3g} (largest step LCP residual)", summary.max_lcp_residual)},
                        {"step matrix", summary.step_matrix_monotone ? "monotone (a step without solution would be proved so)"
                                                                     : "not monotone (Lemke's method may miss a solution)"}};
  if (!summary.warning.empty()) {
    run.solver_figures.emplace_back("warning", summary.warning);
    fmt::print(stderr, "hysim simulate: warning: {}\n", summary.warning);
  }
  run.extra = {{"h", summary.h_used},
               {"warning", summary.warning},
               {"theta", summary.theta_used},
               {"switches", summary.switches},
               {"warm_starts", summary.warm_starts},
               {"lcp_pivots", summary.lcp_pivots},
               {"max_lcp_residual", summary.max_lcp_residual},
               {"step_matrix_monotone", summary.step_matrix_monotone}};
  run.states = model.states;
  run.parameter_table = entry.parameters;
  run.parameters = parameters.values();
  run.initial_state = model.x0;
  return run;
}

}  // namespace hysim::runs
